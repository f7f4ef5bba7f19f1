// Tests for smplsynth/render/text.hpp: the pixels of 'I' and '|' against the glyphs' definition in
// the font's BDF source, worked out by hand (not read from src/render/font_6x13.cpp); widths by
// code point; the advance from one glyph to the next; clipping; the '?' for a code point the
// font lacks; and the error for text that is not UTF-8.
#include "smplsynth/render/text.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "support/test_data.hpp"

namespace smplsynth::render {
namespace {

using smplsynth::testing::throws_error_with;

// Whether pixel (x, y) of the picture is black (text) rather than white (background).
bool dark(const RgbImage& image, int x, int y) {
  return image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)] == 0;
}

// Draws `text` at (x, y) on a white W×H picture.
RgbImage drawn(std::string_view text, int x, int y, int width = 20, int height = 20) {
  RgbImage image = blank_image(width, height);
  draw_text(image, x, y, text);
  return image;
}

// Every pixel of a 20×20 picture with one glyph drawn at (3, 2): dark exactly where `set` says,
// in glyph coordinates (column, row).
void expect_glyph(const RgbImage& image, const std::function<bool(int, int)>& set) {
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int column = x - 3, row = y - 2;
      const bool inside = column >= 0 && column < 6 && row >= 0 && row < 13;
      EXPECT_EQ(dark(image, x, y), inside && set(column, row)) << "pixel " << x << ", " << y;
    }
}

TEST(DrawText, DrawsTheGlyphsOfTheBdfSource) {
  // 6x13.bdf, STARTCHAR I: BITMAP 00 00 70 20 20 20 20 20 20 20 70 00 00. 0x70 = 0111 0000 sets
  // columns 1 to 3 (the serifs, rows 2 and 10), 0x20 = 0010 0000 column 2 (the stem, rows 3–9).
  expect_glyph(drawn("I", 3, 2), [](int column, int row) {
    return ((row == 2 || row == 10) && column >= 1 && column <= 3) ||
           (row >= 3 && row <= 9 && column == 2);
  });
  // STARTCHAR bar: BITMAP 00 00 20 20 20 20 20 20 20 20 20 00 00: column 2 of rows 2–10.
  expect_glyph(drawn("|", 3, 2),
               [](int column, int row) { return row >= 2 && row <= 10 && column == 2; });
}

TEST(DrawText, DrawsInTheColourGiven) {
  RgbImage image = blank_image(10, 15);
  draw_text(image, 0, 0, "|", Eigen::Vector3f(1.0f, 0.0f, 0.5f));
  const std::size_t at = 3 * (5 * 10 + 2);  // row 5, column 2: the bar's stem
  EXPECT_EQ(image.rgb[at], 255);
  EXPECT_EQ(image.rgb[at + 1], 0);
  EXPECT_EQ(image.rgb[at + 2], 128);
}

TEST(TextWidth, IsSixPixelsACodePoint) {
  EXPECT_EQ(text_width(""), 0);
  EXPECT_EQ(text_width("I"), kGlyphWidth);
  EXPECT_EQ(text_width("pose mesh"), 9 * kGlyphWidth);
  EXPECT_EQ(text_width("ground truth"),
            text_width("ground") + text_width(" ") + text_width("truth"));
  EXPECT_EQ(text_width("2×3 m²"), 6 * kGlyphWidth);  // 8 bytes, 6 code points
}

TEST(DrawText, AdvancesOneGlyphWidthAChar) {
  RgbImage apart = blank_image(40, 20);
  draw_text(apart, 4, 3, "I");
  draw_text(apart, 4 + text_width("I"), 3, "|");
  draw_text(apart, 4 + text_width("I|"), 3, "×");
  EXPECT_EQ(drawn("I|×", 4, 3, 40).rgb, apart.rgb);
}

TEST(DrawText, ClipsAtTheEdges) {
  const RgbImage shifted = drawn("I", -2, -3);  // the glyph's columns 2.., rows 3..
  EXPECT_TRUE(dark(shifted, 0, 0));             // the stem, column 2, row 3
  EXPECT_FALSE(dark(shifted, 1, 0));
  const RgbImage off = drawn("II", 100, 100);
  EXPECT_EQ(off.rgb, blank_image(20, 20).rgb);
}

TEST(DrawText, DrawsAQuestionMarkForACodePointTheFontLacks) {
  EXPECT_EQ(drawn("€", 3, 2).rgb, drawn("?", 3, 2).rgb);
  EXPECT_NE(drawn("×", 3, 2).rgb, drawn("?", 3, 2).rgb);
  EXPECT_NE(drawn("²", 3, 2).rgb, drawn("?", 3, 2).rgb);
}

TEST(DrawText, RefusesTextThatIsNotUtf8) {
  RgbImage image = blank_image(10, 10);
  EXPECT_TRUE(throws_error_with([&] { draw_text(image, 0, 0, "ab\xff"); }, {"expected UTF-8"}));
  EXPECT_TRUE(throws_error_with([] { text_width("\xc3"); }, {"expected UTF-8"}));
}

}  // namespace
}  // namespace smplsynth::render
