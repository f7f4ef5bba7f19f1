#include "smplsynth/core/utf8.hpp"

#include <gtest/gtest.h>

namespace smplsynth {
namespace {

TEST(Utf8, EncodesEachLengthAsTheStandardSays) {
  // RFC 3629 examples: U+0041, U+00E9, U+20AC, U+1F600.
  std::string out;
  for (const std::uint32_t code : {0x41u, 0xE9u, 0x20ACu, 0x1F600u})
    append_utf8(out, code);
  EXPECT_EQ(out, "A\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80");
  EXPECT_EQ(decode_utf8(out), (std::vector<std::uint32_t>{0x41, 0xE9, 0x20AC, 0x1F600}));
}

TEST(Utf8, RefusesMalformedText) {
  EXPECT_FALSE(decode_utf8("\xC3").has_value());              // truncated
  EXPECT_FALSE(decode_utf8("\x80").has_value());              // stray continuation byte
  EXPECT_FALSE(decode_utf8("\xC0\xAF").has_value());          // overlong '/'
  EXPECT_FALSE(decode_utf8("\xED\xA0\x80").has_value());      // surrogate U+D800
  EXPECT_FALSE(decode_utf8("\xF4\x90\x80\x80").has_value());  // beyond U+10FFFF
  EXPECT_EQ(decode_utf8(""), std::vector<std::uint32_t>{});
}

}  // namespace
}  // namespace smplsynth
