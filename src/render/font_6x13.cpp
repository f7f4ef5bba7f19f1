// The glyph data of X11's misc-fixed 6x13 font,
// "-Misc-Fixed-Medium-R-SemiCondensed--13-120-75-75-C-60-ISO10646-1".
//
// Licence: public domain. The font's COPYRIGHT property reads "Public domain font.  Share and
// enjoy.", and Debian's copyright file of xfonts-base says the same of font-misc-misc, where the
// font comes from.
//
// Source: Debian 12's xfonts-base 1:1.0.5+nmu1, /usr/share/fonts/X11/misc/6x13.pcf.gz, turned
// into BDF by Debian's pcf2bdf 1.07. Every glyph of that font has the bounding box 6×13 at
// (0, −2), so each entry below is the glyph's 13 BITMAP lines of the BDF, unchanged and
// concatenated, for printable ASCII, ×, · and ²; the comment is its STARTCHAR name.
#include "font_6x13.hpp"

#include <array>

namespace smplsynth::render {
namespace {

constexpr std::array kGlyphs{
    FontGlyph{U' ', "00000000000000000000000000"},       // space
    FontGlyph{U'!', "00002020202020202000200000"},       // exclam
    FontGlyph{U'"', "00005050500000000000000000"},       // quotedbl
    FontGlyph{U'#', "0000005050F850F85050000000"},       // numbersign
    FontGlyph{U'$', "00002078A0A0702828F0200000"},       // dollar
    FontGlyph{U'%', "000048A85010204050A8900000"},       // percent
    FontGlyph{U'&', "00000040A0A040A09890680000"},       // ampersand
    FontGlyph{U'\'', "00002020200000000000000000"},      // quotesingle
    FontGlyph{U'(', "00102020404040404020201000"},       // parenleft
    FontGlyph{U')', "00402020101010101020204000"},       // parenright
    FontGlyph{U'*', "000020A870A820000000000000"},       // asterisk
    FontGlyph{U'+', "000000002020F8202000000000"},       // plus
    FontGlyph{U',', "00000000000000000030204000"},       // comma
    FontGlyph{U'-', "000000000000F8000000000000"},       // hyphen
    FontGlyph{U'.', "00000000000000000020702000"},       // period
    FontGlyph{U'/', "00000808101020404080800000"},       // slash
    FontGlyph{U'0', "00002050888888888850200000"},       // zero
    FontGlyph{U'1', "00002060A02020202020F80000"},       // one
    FontGlyph{U'2', "00007088880810204080F80000"},       // two
    FontGlyph{U'3', "0000F808102070080888700000"},       // three
    FontGlyph{U'4', "0000101030505090F810100000"},       // four
    FontGlyph{U'5', "0000F88080B0C8080888700000"},       // five
    FontGlyph{U'6', "000070888080F0888888700000"},       // six
    FontGlyph{U'7', "0000F808101020204040400000"},       // seven
    FontGlyph{U'8', "00007088888870888888700000"},       // eight
    FontGlyph{U'9', "00007088888878080888700000"},       // nine
    FontGlyph{U':', "00000000207020000020702000"},       // colon
    FontGlyph{U';', "00000000207020000030204000"},       // semicolon
    FontGlyph{U'<', "00000810204080402010080000"},       // less
    FontGlyph{U'=', "0000000000F80000F800000000"},       // equal
    FontGlyph{U'>', "00008040201008102040800000"},       // greater
    FontGlyph{U'?', "00007088880810202000200000"},       // question
    FontGlyph{U'@', "000070888898A8A8B080780000"},       // at
    FontGlyph{U'A', "00002050888888F88888880000"},       // A
    FontGlyph{U'B', "0000F048484870484848F00000"},       // B
    FontGlyph{U'C', "00007088808080808088700000"},       // C
    FontGlyph{U'D', "0000F048484848484848F00000"},       // D
    FontGlyph{U'E', "0000F8808080F0808080F80000"},       // E
    FontGlyph{U'F', "0000F8808080F0808080800000"},       // F
    FontGlyph{U'G', "00007088808080988888700000"},       // G
    FontGlyph{U'H', "000088888888F8888888880000"},       // H
    FontGlyph{U'I', "00007020202020202020700000"},       // I
    FontGlyph{U'J', "00003810101010101090600000"},       // J
    FontGlyph{U'K', "0000888890A0C0A09088880000"},       // K
    FontGlyph{U'L', "00008080808080808080F80000"},       // L
    FontGlyph{U'M', "00008888D8A8A8888888880000"},       // M
    FontGlyph{U'N', "000088C8C8A8A8989888880000"},       // N
    FontGlyph{U'O', "00007088888888888888700000"},       // O
    FontGlyph{U'P', "0000F0888888F0808080800000"},       // P
    FontGlyph{U'Q', "000070888888888888A8700800"},       // Q
    FontGlyph{U'R', "0000F0888888F0A09088880000"},       // R
    FontGlyph{U'S', "00007088808070080888700000"},       // S
    FontGlyph{U'T', "0000F820202020202020200000"},       // T
    FontGlyph{U'U', "00008888888888888888700000"},       // U
    FontGlyph{U'V', "00008888888850505020200000"},       // V
    FontGlyph{U'W', "000088888888A8A8A8A8500000"},       // W
    FontGlyph{U'X', "00008888505020505088880000"},       // X
    FontGlyph{U'Y', "00008888505020202020200000"},       // Y
    FontGlyph{U'Z', "0000F808101020404080F80000"},       // Z
    FontGlyph{U'[', "00704040404040404040407000"},       // bracketleft
    FontGlyph{U'\\', "00008080404020101008080000"},      // backslash
    FontGlyph{U']', "00701010101010101010107000"},       // bracketright
    FontGlyph{U'^', "00002050880000000000000000"},       // asciicircum
    FontGlyph{U'_', "0000000000000000000000F800"},       // underscore
    FontGlyph{U'`', "00201000000000000000000000"},       // grave
    FontGlyph{U'a', "00000000007008788898680000"},       // a
    FontGlyph{U'b', "0000808080F088888888F00000"},       // b
    FontGlyph{U'c', "00000000007088808088700000"},       // c
    FontGlyph{U'd', "00000808087888888888780000"},       // d
    FontGlyph{U'e', "00000000007088F88088700000"},       // e
    FontGlyph{U'f', "000030484040F0404040400000"},       // f
    FontGlyph{U'g', "00000000007088888878088870"},       // g
    FontGlyph{U'h', "0000808080B0C8888888880000"},       // h
    FontGlyph{U'i', "00000020006020202020700000"},       // i
    FontGlyph{U'j', "00000010003010101010909060"},       // j
    FontGlyph{U'k', "000080808090A0C0A090880000"},       // k
    FontGlyph{U'l', "00006020202020202020700000"},       // l
    FontGlyph{U'm', "0000000000D0A8A8A8A8880000"},       // m
    FontGlyph{U'n', "0000000000B0C8888888880000"},       // n
    FontGlyph{U'o', "00000000007088888888700000"},       // o
    FontGlyph{U'p', "0000000000F0888888F0808080"},       // p
    FontGlyph{U'q', "00000000007888888878080808"},       // q
    FontGlyph{U'r', "0000000000B0C8808080800000"},       // r
    FontGlyph{U's', "00000000007088601088700000"},       // s
    FontGlyph{U't', "0000004040F040404048300000"},       // t
    FontGlyph{U'u', "00000000008888888898680000"},       // u
    FontGlyph{U'v', "00000000008888885050200000"},       // v
    FontGlyph{U'w', "00000000008888A8A8A8500000"},       // w
    FontGlyph{U'x', "00000000008850202050880000"},       // x
    FontGlyph{U'y', "00000000008888889868088870"},       // y
    FontGlyph{U'z', "0000000000F810204080F80000"},       // z
    FontGlyph{U'{', "001820202020C0202020201800"},       // braceleft
    FontGlyph{U'|', "00002020202020202020200000"},       // bar
    FontGlyph{U'}', "00C0202020201820202020C000"},       // braceright
    FontGlyph{U'~', "000048A8900000000000000000"},       // asciitilde
    FontGlyph{U'\u00B2', "0040A02040E000000000000000"},  // twosuperior
    FontGlyph{U'\u00B7', "00000000000030000000000000"},  // periodcentered
    FontGlyph{U'\u00D7', "00000000008850205088000000"},  // multiply
};

}  // namespace

std::span<const FontGlyph> font_6x13() {
  return kGlyphs;
}

}  // namespace smplsynth::render
