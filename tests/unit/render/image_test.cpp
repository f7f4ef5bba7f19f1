// Tests for smplsynth/render/image.hpp: a blank picture's bytes, a box clipped to the picture,
// and pictures stacked one under another.
#include "smplsynth/render/image.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace smplsynth::render {
namespace {

TEST(BlankImage, IsOneColourOfWxHPixels) {
  const RgbImage image = blank_image(3, 2, Eigen::Vector3f(1.0f, 0.5f, 0.0f));
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 2);
  std::vector<std::uint8_t> expected;
  for (int p = 0; p < 6; ++p)
    expected.insert(expected.end(), {255, 128, 0});
  EXPECT_EQ(image.rgb, expected);
}

TEST(FillBox, ClipsToThePicture) {
  RgbImage image = blank_image(4, 3);
  fill_box(image, 2, -1, 10, 2, Eigen::Vector3f::Zero());  // covers columns 2–3 of row 0
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      EXPECT_EQ(image.rgb[3 * (y * 4 + x)], (y == 0 && x >= 2) ? 0 : 255) << x << ", " << y;
  fill_box(image, -5, -5, 2, 2, Eigen::Vector3f::Zero());  // wholly outside: nothing
  fill_box(image, 1, 1, -3, 2, Eigen::Vector3f::Zero());   // empty: nothing
  EXPECT_EQ(image.rgb[3 * (1 * 4 + 0)], 255);
}

TEST(Stacked, PutsPicturesUnderOneAnotherLeftAligned) {
  const std::array pictures{blank_image(2, 1, Eigen::Vector3f::Zero()),
                            blank_image(3, 2, Eigen::Vector3f(1.0f, 0.0f, 0.0f))};
  const RgbImage sheet = stacked(pictures);
  EXPECT_EQ(sheet.width, 3);
  EXPECT_EQ(sheet.height, 3);
  const std::vector<std::uint8_t> expected{0,   0, 0, 0,   0, 0, 255, 255, 255,  // row 0
                                           255, 0, 0, 255, 0, 0, 255, 0,   0,    // row 1
                                           255, 0, 0, 255, 0, 0, 255, 0,   0};   // row 2
  EXPECT_EQ(sheet.rgb, expected);
}

}  // namespace
}  // namespace smplsynth::render
