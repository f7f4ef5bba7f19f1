// Text in pictures: one line of UTF-8 in X11's misc-fixed 6x13 bitmap font (public domain; its
// glyph data and source are in src/render/font_6x13.cpp), for the titles, legends and labels of
// the sheets.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "smplsynth/render/image.hpp"

namespace smplsynth::render {

inline constexpr int kGlyphWidth = 6;   // pixels a character advances: the font is fixed-width
inline constexpr int kTextHeight = 13;  // pixels a line: ascent 11 (capitals 9) over descent 2

// The pixels `text` spans from left to right: kGlyphWidth per code point. Throws Error for
// text that is not UTF-8.
int text_width(std::string_view text);

// Draws `text` (UTF-8, one line) with the top-left corner of its first glyph at pixel (x, y):
// the glyphs' set pixels in `colour` (RGB in [0, 1]), the rest left as they were; what falls
// outside the image is clipped. The font holds printable ASCII, ×, · and ² (m²); any other code
// point is drawn as '?'. Throws Error for text that is
// not UTF-8.
void draw_text(RgbImage& image, int x, int y, std::string_view text,
               const Eigen::Vector3f& colour = Eigen::Vector3f::Zero());

}  // namespace smplsynth::render
