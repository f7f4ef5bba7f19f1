// Tests for smplsynth/render/vertex_colours.hpp: parts take the palette's colours; the order ramp
// runs red → yellow → green → cyan → blue → magenta and changes little from one index to the next.
#include "smplsynth/render/vertex_colours.hpp"

#include <gtest/gtest.h>

#include "smplsynth/render/shade.hpp"
#include "support/test_data.hpp"

namespace smplsynth::render {
namespace {

std::array<int, 3> rgb(const VertexColours& colours, Eigen::Index v) {
  return {colours(v, 0), colours(v, 1), colours(v, 2)};
}

TEST(PartColours, ArePaletteEntries) {
  const std::vector<std::int32_t> part = {0, 23, 5};
  const VertexColours colours = part_colours(part);
  const auto palette = part_palette();
  for (Eigen::Index v = 0; v < 3; ++v)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(colours(v, c), std::lround(palette[std::size_t(part[std::size_t(v)])][c] * 255));
  // Trees beyond SMPL's 24 joints (SMPL+H's fingers, SMAL's tail) repeat the palette.
  const VertexColours beyond = part_colours(std::vector<std::int32_t>{24, 24 + 23, 51});
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(beyond(0, c), std::lround(palette[0][c] * 255));
    EXPECT_EQ(beyond(1, c), std::lround(palette[23][c] * 255));
    EXPECT_EQ(beyond(2, c), std::lround(palette[3][c] * 255));
  }
  const std::vector<std::int32_t> bad = {-1};
  EXPECT_TRUE(testing::throws_error_with([&] { part_colours(bad); }, {"vertex 0", "part -1"}));
}

TEST(OrderColours, RampFromRedToMagentaInSmallSteps) {
  const VertexColours colours = order_colours(601);
  EXPECT_EQ(rgb(colours, 0), (std::array<int, 3>{255, 0, 0}));
  EXPECT_EQ(rgb(colours, 120), (std::array<int, 3>{255, 255, 0}));  // hue 60°
  EXPECT_EQ(rgb(colours, 240), (std::array<int, 3>{0, 255, 0}));    // 120°
  EXPECT_EQ(rgb(colours, 360), (std::array<int, 3>{0, 255, 255}));  // 180°
  EXPECT_EQ(rgb(colours, 480), (std::array<int, 3>{0, 0, 255}));    // 240°
  EXPECT_EQ(rgb(colours, 600), (std::array<int, 3>{255, 0, 255}));  // 300°
  for (Eigen::Index v = 1; v < 601; ++v)
    for (int c = 0; c < 3; ++c)
      EXPECT_LE(std::abs(int(colours(v, c)) - int(colours(v - 1, c))), 3) << v;
  EXPECT_EQ(order_colours(1).rows(), 1);
}

}  // namespace
}  // namespace smplsynth::render
