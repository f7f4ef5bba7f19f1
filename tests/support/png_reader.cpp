#include "support/png_reader.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cstring>

namespace smplsynth::testing {

render::RgbImage read_png(const std::filesystem::path& path) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&image, path.c_str())) << image.message;
  image.format = PNG_FORMAT_RGB;
  render::RgbImage out;
  out.width = int(image.width);
  out.height = int(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) << image.message;
  png_image_free(&image);
  return out;
}

std::vector<std::uint8_t> pixel(const render::RgbImage& image, int x, int y) {
  const auto at = image.rgb.begin() + 3 * (std::ptrdiff_t{y} * image.width + x);
  return {at, at + 3};
}

}  // namespace smplsynth::testing
