#include "smplsynth/core/printable.hpp"

#include <gtest/gtest.h>

namespace smplsynth {
namespace {

TEST(Printable, EscapesEveryByteATerminalWouldHideOrMangle) {
  EXPECT_EQ(printable("id1_2.obj id3_4.obj"), "id1_2.obj id3_4.obj");
  EXPECT_EQ(printable(std::string_view("a\0b\tc\nd\re", 9)), "a\\0b\\tc\\nd\\re");
  EXPECT_EQ(printable("\x01\x1b[2J\x7f\xc3\xa9"), "\\x01\\x1b[2J\\x7f\\xc3\\xa9");
}

TEST(Printable, ShowsTheFirst80BytesOfALongLine) {
  const std::string line(100, 'x');
  EXPECT_EQ(printable(line), std::string(80, 'x') + "...");
  EXPECT_EQ(printable(std::string(80, 'x')), std::string(80, 'x'));
}

}  // namespace
}  // namespace smplsynth
