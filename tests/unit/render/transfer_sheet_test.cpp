// Tests for smplsynth/render/transfer_sheet.hpp: the sheet is its rows' cells under a header band,
// taller by one line for each labelled row; the columns' titles and a row's label are drawn where
// the layout puts them (as draw_text draws them, its own pixels tested in text_test.cpp); the
// prediction's colour bar runs from white to red, monotonically, and its range is labelled; and
// the errors for a bad scale or label.
#include "smplsynth/render/transfer_sheet.hpp"

#include <gtest/gtest.h>

#include "smplsynth/render/error_map.hpp"
#include "support/png_reader.hpp"
#include "support/test_data.hpp"
#include "support/test_meshes.hpp"

namespace smplsynth::render {
namespace {

using smplsynth::testing::pixel;
using smplsynth::testing::read_png;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

constexpr int kCellWidth = 100, kCellHeight = 96;

// A row of spheres whose prediction is the target pushed out by up to 3 cm (with error_scale
// 5 cm, its faces range from white to pink).
TransferSheetRow sphere_row(std::string label = "") {
  const testing::Mesh sphere = testing::icosphere(2, 0.5);
  RowMatrixXf prediction = sphere.vertices;
  for (Eigen::Index v = 0; v < prediction.rows(); ++v)
    prediction.row(v) *= 1.0f + 0.06f * std::max(0.0f, sphere.vertices(v, 1));
  return {sphere.vertices, sphere.vertices * 0.8f, prediction, sphere.vertices, std::move(label)};
}

RgbImage written_sheet(const std::filesystem::path& path,
                       const std::vector<TransferSheetRow>& rows) {
  write_transfer_sheet(path, rows, testing::icosphere(2, 0.5).faces,
                       {kCellWidth, kCellHeight, 0.05});
  return read_png(path);
}

// The pixels of the box [x, x + width) × [y, y + height) of `image`, as a picture of their own.
RgbImage crop(const RgbImage& image, int x, int y, int width, int height) {
  RgbImage box = blank_image(width, height);
  for (int row = 0; row < height; ++row)
    std::copy_n(image.rgb.begin() + 3 * ((y + row) * image.width + x), 3 * width,
                box.rgb.begin() + 3 * row * width);
  return box;
}

// `text` as draw_text draws it on white at the box's origin.
RgbImage text_box(std::string_view text, int width, int height) {
  RgbImage box = blank_image(width, height);
  draw_text(box, 0, 0, text);
  return box;
}

int darkest(const RgbImage& image) {
  return *std::min_element(image.rgb.begin(), image.rgb.end());
}

TEST(WriteTransferSheet, IsTheCellsUnderAHeaderAndALineForEachLabel) {
  ScratchDir dir;
  const RgbImage plain = written_sheet(dir / "plain.png", {sphere_row(), sphere_row()});
  EXPECT_EQ(plain.width, 4 * kCellWidth);
  EXPECT_EQ(plain.height, kLegendBandHeight + 2 * kCellHeight);
  const RgbImage labelled =
      written_sheet(dir / "labelled.png", {sphere_row("train, best 1"), sphere_row()});
  EXPECT_EQ(labelled.height, kLegendBandHeight + kRowLabelHeight + 2 * kCellHeight);
  // The label, left in its line under the header (its top pixel row is the grey separator).
  const int label_top = kLegendBandHeight + 1;
  const int label_width = text_width("train, best 1");
  EXPECT_EQ(crop(labelled, kBandMargin, label_top, label_width, kTextHeight).rgb,
            text_box("train, best 1", label_width, kTextHeight).rgb);
  EXPECT_EQ(pixel(labelled, 4, kLegendBandHeight), (std::vector<std::uint8_t>{200, 200, 200}));
}

TEST(WriteTransferSheet, TitlesTheColumns) {
  ScratchDir dir;
  const RgbImage sheet = written_sheet(dir / "sheet.png", {sphere_row()});
  for (int c = 0; c < 4; ++c) {
    const std::string& title = kTransferSheetTitles[c];
    const int x = c * kCellWidth + kBandMargin, width = text_width(title);
    const RgbImage drawn = crop(sheet, x, kBandTitleTop, width, kTextHeight);
    EXPECT_EQ(drawn.rgb, text_box(title, width, kTextHeight).rgb) << title;
    EXPECT_EQ(darkest(drawn), 0) << title;  // black where the glyphs are
    // White after the title, up to the next column's.
    EXPECT_EQ(darkest(crop(sheet, x + width, kBandTitleTop, kCellWidth - kBandMargin - width,
                           kTextHeight)),
              255)
        << title;
  }
}

TEST(WriteTransferSheet, ShowsThePredictionsColoursFromWhiteToRed) {
  ScratchDir dir;
  const RgbImage sheet = written_sheet(dir / "sheet.png", {sphere_row()});
  // The bar: in the prediction column (the third), inside its margins, under the title.
  const int left = 2 * kCellWidth + kBandMargin, width = kCellWidth - 2 * kBandMargin;
  const int bar_top = kBandTitleTop + kTextHeight + 4, middle = bar_top + kErrorBarHeight / 2;
  EXPECT_EQ(pixel(sheet, left, middle), (std::vector<std::uint8_t>{200, 200, 200}));  // its edge
  EXPECT_EQ(pixel(sheet, left + 1, middle), (std::vector<std::uint8_t>{255, 255, 255}));
  EXPECT_EQ(pixel(sheet, left + width - 2, middle), (std::vector<std::uint8_t>{255, 0, 0}));
  for (int x = left + 1; x + 1 < left + width - 1; ++x) {
    const std::vector<std::uint8_t> here = pixel(sheet, x, middle),
                                    next = pixel(sheet, x + 1, middle);
    EXPECT_EQ(here[0], 255) << x;
    EXPECT_EQ(here[1], here[2]) << x;
    EXPECT_GE(here[1], next[1]) << x;  // monotonic: never whiter to the right
  }
  // Its range in mm: "0.0 mm" under its left end, "50.0 mm" ending under its right one.
  const int labels = bar_top + kErrorBarHeight + 2;
  EXPECT_EQ(crop(sheet, left, labels, text_width("0.0 mm"), kTextHeight).rgb,
            text_box("0.0 mm", text_width("0.0 mm"), kTextHeight).rgb);
  const int high = text_width("50.0 mm");
  EXPECT_EQ(crop(sheet, left + width - high, labels, high, kTextHeight).rgb,
            text_box("50.0 mm", high, kTextHeight).rgb);
}

TEST(WriteTransferSheet, RefusesABadScaleOrLabel) {
  ScratchDir dir;
  const FaceMatrix faces = testing::icosphere(2, 0.5).faces;
  EXPECT_TRUE(throws_error_with(
      [&] {
        write_transfer_sheet(dir / "s.png", {sphere_row()}, faces, {160, 256, 0.0});
      },
      {"s.png", "error_scale: expected a positive length"}));
  EXPECT_TRUE(
      throws_error_with([&] { write_transfer_sheet(dir / "s.png", {sphere_row("\xff")}, faces); },
                        {"expected UTF-8"}));
  EXPECT_TRUE(throws_error_with([&] { write_transfer_sheet(dir / "s.png", {}, faces); },
                                {"s.png", "at least one row"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "s.png"));
}

}  // namespace
}  // namespace smplsynth::render
