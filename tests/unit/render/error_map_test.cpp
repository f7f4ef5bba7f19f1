// Tests for smplsynth/render/error_map.hpp and mesh_sheet.hpp: the ramp's ends and middle by hand,
// a face's colour from its corners' mean, the picture's size from its cells and its legend band,
// the legend (a title, a bar from white to red, its range in mm), and the errors for a ramp that
// runs nowhere and for values of the wrong count.
#include "smplsynth/render/error_map.hpp"

#include <gtest/gtest.h>

#include "smplsynth/render/mesh_sheet.hpp"
#include "support/png_reader.hpp"
#include "support/test_data.hpp"
#include "support/test_meshes.hpp"

namespace smplsynth::render {
namespace {

using smplsynth::testing::pixel;
using smplsynth::testing::read_png;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

TEST(ErrorColour, RunsFromWhiteAtLowToRedAtHigh) {
  const ErrorRamp ramp{0.02, 0.06};
  EXPECT_EQ(error_colour(0.02, ramp), Eigen::Vector3f(1, 1, 1));
  EXPECT_EQ(error_colour(0.0, ramp), Eigen::Vector3f(1, 1, 1));  // clamped below
  EXPECT_EQ(error_colour(0.04, ramp), Eigen::Vector3f(1, 0.5f, 0.5f));
  EXPECT_EQ(error_colour(0.06, ramp), Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(error_colour(1.0, ramp), Eigen::Vector3f(1, 0, 0));  // clamped above
  const VertexColours bytes = vertex_error_colours(Eigen::Vector3d(0.02, 0.04, 0.06), ramp);
  EXPECT_EQ(bytes(1, 0), 255);
  EXPECT_EQ(bytes(1, 1), 128);  // 127.5 rounds up
  EXPECT_EQ(bytes(2, 2), 0);
}

TEST(FaceErrorColours, TakeTheMeanOfTheCorners) {
  FaceMatrix faces(2, 3);
  faces << 0, 1, 2, 1, 2, 3;
  const Eigen::Vector4d values(0.0, 0.3, 0.6, 0.9);
  const std::vector<Eigen::Vector3f> colours = face_error_colours(values, faces, {0.0, 0.9});
  ASSERT_EQ(colours.size(), 2u);
  EXPECT_NEAR(colours[0](1), 1.0f - 0.3f / 0.9f, 1e-6f);  // mean 0.3
  EXPECT_NEAR(colours[1](1), 1.0f - 0.6f / 0.9f, 1e-6f);  // mean 0.6
}

// A sphere's error map whose values rise with y, on the ramp [-0.5, 0.5] m.
struct SphereMap {
  testing::Mesh sphere = testing::icosphere(2, 0.5);
  Eigen::VectorXd values = sphere.vertices.col(1).cast<double>();  // brighter red towards +y
};

TEST(WriteErrorMapPicture, IsTwoCellsUnderALegendAndRefusesBadInput) {
  ScratchDir dir;
  const SphereMap map;
  write_error_map_picture(dir / "map.png", map.sphere.vertices, map.sphere.faces, map.values,
                          {-0.5, 0.5}, "train", 64, 96);
  const RgbImage picture = read_png(dir / "map.png");
  EXPECT_EQ(picture.width, 128);                      // front and back
  EXPECT_EQ(picture.height, kLegendBandHeight + 96);  // the legend's band over the cells
  EXPECT_TRUE(throws_error_with(
      [&] {
        write_error_map_picture(dir / "flat.png", map.sphere.vertices, map.sphere.faces, map.values,
                                {0.1, 0.1}, "train");
      },
      {"flat.png", "low value to a higher one"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        write_error_map_picture(dir / "few.png", map.sphere.vertices, map.sphere.faces,
                                map.values.head(10), {0.0, 1.0}, "train");
      },
      {"few.png", "expected 162 per-vertex values, got 10"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "flat.png"));
}

TEST(WriteErrorMapPicture, HasATitleAndAColourBarWithItsRangeInMillimetres) {
  ScratchDir dir;
  const SphereMap map;
  write_error_map_picture(dir / "map.png", map.sphere.vertices, map.sphere.faces, map.values,
                          {0.004, 0.0125}, "test-seen, mean error per vertex", 128, 96);
  const RgbImage picture = read_png(dir / "map.png");
  // What the band should hold, drawn by the functions that text_test.cpp and the sheet's tests
  // check: the title at (kBandMargin, kBandTitleTop), the legend kBandMargin in from both sides.
  RgbImage band = blank_image(256, kLegendBandHeight);
  draw_text(band, kBandMargin, kBandTitleTop, "test-seen, mean error per vertex");
  draw_error_legend(band, kBandMargin, kBandTitleTop + kTextHeight + 4, 256 - 2 * kBandMargin,
                    {0.004, 0.0125});
  EXPECT_EQ(std::vector<std::uint8_t>(picture.rgb.begin(), picture.rgb.begin() + band.rgb.size()),
            band.rgb);
  // The bar's interior, left to right: white, then ever redder, then red.
  const int middle = kBandTitleTop + kTextHeight + 4 + kErrorBarHeight / 2;
  const int first = kBandMargin + 1, last = 256 - kBandMargin - 2;
  EXPECT_EQ(pixel(picture, first, middle), (std::vector<std::uint8_t>{255, 255, 255}));
  EXPECT_EQ(pixel(picture, last, middle), (std::vector<std::uint8_t>{255, 0, 0}));
  for (int x = first; x < last; ++x)
    EXPECT_GE(pixel(picture, x, middle)[1], pixel(picture, x + 1, middle)[1]) << x;
  // The labels: "4.0 mm" and "12.5 mm" (the ramp's metres × 1000, to 0.1 mm) under the ends.
  const int labels = kBandTitleTop + kTextHeight + 4 + kErrorBarHeight + 2;
  RgbImage expected = blank_image(256, kTextHeight);
  draw_text(expected, kBandMargin, 0, "4.0 mm");
  draw_text(expected, 256 - kBandMargin - text_width("12.5 mm"), 0, "12.5 mm");
  EXPECT_EQ(std::vector<std::uint8_t>(picture.rgb.begin() + 3 * 256 * labels,
                                      picture.rgb.begin() + 3 * 256 * (labels + kTextHeight)),
            expected.rgb);
}

TEST(WriteMeshSheet, RefusesColoursOfAnotherCount) {
  ScratchDir dir;
  const testing::Mesh sphere = testing::icosphere(1);
  const std::vector<std::vector<SheetCell>> rows{
      {{sphere.vertices, {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)}, View::kFront}}};
  EXPECT_TRUE(throws_error_with([&] { write_mesh_sheet(dir / "s.png", rows, sphere.faces); },
                                {"s.png", "expected 1 or 80 face colours, got 2"}));
}

}  // namespace
}  // namespace smplsynth::render
