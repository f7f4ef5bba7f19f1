// PNG output (libpng): 8-bit RGB pictures, written atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

namespace smplsynth::render {

// Writes an 8-bit RGB PNG:
//   width, height  W, H pixels, ≥ 1
//   rgb            H×W×3 bytes, row-major, row 0 at the top (what shade() returns)
// The picture goes to a temporary file beside `path` that is renamed onto it once complete, so
// `path` is either left as it was or holds the whole picture; the temporary is removed on
// failure. Throws Error naming `path` for a size that does not match `rgb`, a file that cannot
// be created, written or renamed, and any libpng error.
void write_png(const std::filesystem::path& path, int width, int height,
               std::span<const std::uint8_t> rgb);

}  // namespace smplsynth::render
