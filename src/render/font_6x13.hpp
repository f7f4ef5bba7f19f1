// The glyphs of X11's misc-fixed 6x13 bitmap font that render/text.hpp draws with (private to
// render): printable ASCII and the few symbols the pictures write (×, ·, ²).
#pragma once

#include <span>

#include "smplsynth/render/text.hpp"

namespace smplsynth::render {

// One glyph, kGlyphWidth × kTextHeight pixels: its code point and its kTextHeight rows, row 0 at
// the top, as 2 hex digits each (26 in all): bit 7 of a row is its leftmost pixel, bits 7 to 2 its
// 6 pixels.
struct FontGlyph {
  char32_t code;
  const char* rows_hex;
};

// The glyphs, sorted by code point.
std::span<const FontGlyph> font_6x13();

}  // namespace smplsynth::render
