#include "smplsynth/render/image.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace smplsynth::render {
namespace {

std::array<std::uint8_t, 3> bytes_of(const Eigen::Vector3f& colour) {
  std::array<std::uint8_t, 3> bytes{};
  for (int k = 0; k < 3; ++k)
    bytes[k] = static_cast<std::uint8_t>(std::lround(std::clamp(colour(k), 0.0f, 1.0f) * 255.0f));
  return bytes;
}

}  // namespace

RgbImage blank_image(int width, int height, const Eigen::Vector3f& colour) {
  RgbImage image{width, height, std::vector<std::uint8_t>(std::size_t{3} * width * height)};
  fill_box(image, 0, 0, width, height, colour);
  return image;
}

void fill_box(RgbImage& image, int x, int y, int width, int height, const Eigen::Vector3f& colour) {
  const std::array<std::uint8_t, 3> bytes = bytes_of(colour);
  const int x0 = std::max(x, 0), x1 = std::min(x + width, image.width);
  for (int row = std::max(y, 0); row < std::min(y + height, image.height); ++row)
    for (int column = x0; column < x1; ++column)
      std::copy(bytes.begin(), bytes.end(),
                image.rgb.begin() + 3 * (static_cast<std::ptrdiff_t>(row) * image.width + column));
}

RgbImage stacked(std::span<const RgbImage> pictures) {
  int width = 0, height = 0;
  for (const RgbImage& picture : pictures) {
    width = std::max(width, picture.width);
    height += picture.height;
  }
  RgbImage sheet = blank_image(width, height);
  int top = 0;
  for (const RgbImage& picture : pictures)
    for (int row = 0; row < picture.height; ++row, ++top)
      std::copy_n(picture.rgb.begin() + std::ptrdiff_t{3} * row * picture.width, 3 * picture.width,
                  sheet.rgb.begin() + std::ptrdiff_t{3} * top * width);
  return sheet;
}

}  // namespace smplsynth::render
