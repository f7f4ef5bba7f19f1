// Multi-channel OpenEXR images of float32 channels (OpenEXR 3.1), written atomically and read
// back with their statistics in mind: the render passes' file format (docs/render.md).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::io {

// How a channel is stored in the file. write_exr() stores every channel as kFloat.
enum class ExrPixelType { kUint, kHalf, kFloat };
inline constexpr std::array<NamedValue<ExrPixelType>, 3> kExrPixelTypeNames{
    {{ExrPixelType::kUint, "uint32"},
     {ExrPixelType::kHalf, "half"},
     {ExrPixelType::kFloat, "float32"}}};
inline std::string_view to_string(ExrPixelType type) {
  return name_of(kExrPixelTypeNames, type);
}

// One channel of an image: W·H values, row-major, row 0 at the top (index = row · W + column).
struct ExrChannel {
  std::string name;                            // e.g. "depth", "normal.X"
  std::vector<float> values;                   // H×W; read_exr() converts what is stored to float
  ExrPixelType stored = ExrPixelType::kFloat;  // as found in the file (read_exr)
};

// The largest image side read_exr() accepts, in pixels; the most channels; and the most values
// (width × height × channels; 2^27 float32 = 512 MiB) it will allocate.
inline constexpr int kMaxExrSide = 1 << 15;
inline constexpr int kMaxExrChannels = 1024;
inline constexpr long long kMaxExrValues = 1LL << 27;

struct ExrImage {
  int width = 0;                     // W pixels
  int height = 0;                    // H pixels
  std::vector<ExrChannel> channels;  // read_exr(): in OpenEXR's order (sorted by name)

  // The channel called `name`, or nullptr.
  const ExrChannel* find(std::string_view name) const;
};

// Writes `image` as a scanline EXR file, every channel float32 with ZIP compression (lossless).
// Atomic: `path` appears complete or not at all (io/file.hpp). Throws Error naming the file for
// a size outside [1, kMaxExrSide], a channel whose value count is not W·H, an empty or repeated
// channel name, and any OpenEXR error (a folder that cannot be written, ...).
void write_exr(const std::filesystem::path& path, const ExrImage& image);

// Reads every channel of a scanline or tiled EXR file (its first part) over its data window,
// converted to float32 (uint32 values above 2^24 round). Throws Error naming the file for a file
// that is missing or not EXR, a data window with a side outside [1, kMaxExrSide], more than
// kMaxExrChannels channels or kMaxExrValues values, a subsampled channel, and any OpenEXR error
// (truncated or corrupt pixel data).
ExrImage read_exr(const std::filesystem::path& path);

}  // namespace smplsynth::io
