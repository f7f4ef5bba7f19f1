// A PNG reader for the tests: libpng's own simplified reader (png_image), not src/render/png.cpp,
// so that what smplsynth writes is read back by the library's other half.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "smplsynth/render/image.hpp"

namespace smplsynth::testing {

// The picture at `path` as 8-bit RGB; fails the current test (and returns what it could read)
// when libpng cannot read it.
render::RgbImage read_png(const std::filesystem::path& path);

// The RGB bytes of pixel (x, y) of `image`.
std::vector<std::uint8_t> pixel(const render::RgbImage& image, int x, int y);

}  // namespace smplsynth::testing
