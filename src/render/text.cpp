#include "smplsynth/render/text.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "font_6x13.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/printable.hpp"
#include "smplsynth/core/utf8.hpp"

namespace smplsynth::render {
namespace {

std::vector<std::uint32_t> code_points(std::string_view text) {
  std::optional<std::vector<std::uint32_t>> codes = decode_utf8(text);
  if (!codes) fail("text '" + printable(text) + "'", "expected UTF-8");
  return std::move(*codes);
}

// The glyph of `code`, or the font's '?' for a code point it does not hold.
const FontGlyph& glyph_of(std::uint32_t code) {
  const std::span<const FontGlyph> font = font_6x13();
  const auto at = [&](char32_t c) {
    return std::lower_bound(font.begin(), font.end(), c,
                            [](const FontGlyph& g, char32_t v) { return g.code < v; });
  };
  const auto found = at(code);
  return found != font.end() && found->code == code ? *found : *at(U'?');
}

// Row `row` of the glyph: 8 bits, bit 7 its leftmost pixel.
unsigned row_bits(const FontGlyph& glyph, int row) {
  return static_cast<unsigned>(std::stoul(std::string(glyph.rows_hex + 2 * row, 2), nullptr, 16));
}

}  // namespace

int text_width(std::string_view text) {
  return kGlyphWidth * static_cast<int>(code_points(text).size());
}

void draw_text(RgbImage& image, int x, int y, std::string_view text,
               const Eigen::Vector3f& colour) {
  for (const std::uint32_t code : code_points(text)) {
    const FontGlyph& glyph = glyph_of(code);
    for (int row = 0; row < kTextHeight; ++row) {
      const unsigned bits = row_bits(glyph, row);
      for (int column = 0; column < kGlyphWidth; ++column)
        if (bits & (0x80u >> column)) fill_box(image, x + column, y + row, 1, 1, colour);
    }
    x += kGlyphWidth;
  }
}

}  // namespace smplsynth::render
