// Tests for smplsynth/io/exr_file.hpp: values survive a round trip bit for bit (inf and NaN
// included), files written by OpenEXR itself in other pixel types are read and converted, and
// bad input is an Error naming the file.
#include "smplsynth/io/exr_file.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

using namespace smplsynth::testing;

ExrImage two_channel_image() {
  ExrImage image;
  image.width = 3;
  image.height = 2;
  const float inf = std::numeric_limits<float>::infinity();
  image.channels.push_back({"depth", {1.5f, inf, -0.25f, 1e-30f, 3e30f, 0.0f}});
  image.channels.push_back({"part", {-1, 0, 23, 5, 6890, -1}});
  return image;
}

TEST(ExrFile, RoundTripKeepsEveryBit) {
  ScratchDir dir;
  ExrImage image = two_channel_image();
  image.channels[0].values[5] = std::numeric_limits<float>::quiet_NaN();
  write_exr(dir / "a.exr", image);
  const ExrImage back = read_exr(dir / "a.exr");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  ASSERT_EQ(back.channels.size(), 2u);
  for (const ExrChannel& channel : image.channels) {
    const ExrChannel* read = back.find(channel.name);
    ASSERT_NE(read, nullptr) << channel.name;
    EXPECT_EQ(read->stored, ExrPixelType::kFloat);
    ASSERT_EQ(read->values.size(), channel.values.size());
    EXPECT_EQ(std::memcmp(read->values.data(), channel.values.data(),
                          sizeof(float) * channel.values.size()),
              0)
        << channel.name;
  }
  EXPECT_EQ(back.find("nothing"), nullptr);
}

TEST(ExrFile, ReadsHalfAndUintChannelsWrittenByOpenExr) {
  ScratchDir dir;
  const auto path = dir / "typed.exr";
  // A 2×1 image over the data window (10, 20)–(11, 20), as other tools may write.
  Imf::Header header(Imath::Box2i({0, 0}, {31, 31}), Imath::Box2i({10, 20}, {11, 20}));
  header.channels().insert("h", Imf::Channel(Imf::HALF));
  header.channels().insert("u", Imf::Channel(Imf::UINT));
  half halves[2] = {half(0.5f), half(-2.0f)};
  unsigned int uints[2] = {7u, 4000000u};
  Imf::FrameBuffer buffer;
  const Imath::Box2i window = header.dataWindow();
  buffer.insert("h", Imf::Slice::Make(Imf::HALF, halves, window, sizeof(half), 2 * sizeof(half)));
  buffer.insert("u",
                Imf::Slice::Make(Imf::UINT, uints, window, sizeof(unsigned), 2 * sizeof(unsigned)));
  {
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(buffer);
    file.writePixels(1);
  }
  const ExrImage image = read_exr(path);
  EXPECT_EQ(image.width, 2);
  EXPECT_EQ(image.height, 1);
  ASSERT_NE(image.find("h"), nullptr);
  EXPECT_EQ(image.find("h")->stored, ExrPixelType::kHalf);
  EXPECT_EQ(image.find("h")->values, (std::vector<float>{0.5f, -2.0f}));
  EXPECT_EQ(image.find("u")->stored, ExrPixelType::kUint);
  EXPECT_EQ(image.find("u")->values, (std::vector<float>{7.0f, 4000000.0f}));
}

TEST(ExrFile, ReadRefusesAHeaderThatClaimsTooManyValuesBeforeAllocating) {
  // 16384 × 16384 pixels of one channel: within the side limit, but 2^28 values (1 GiB of
  // float32) — more than kMaxExrValues. Only the header (and an empty offset table) is written.
  ScratchDir dir;
  const auto path = dir / "huge.exr";
  {
    Imf::Header header(16384, 16384);
    header.channels().insert("depth", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(path.c_str(), header);
  }
  EXPECT_TRUE(throws_error_with([&] { read_exr(path); },
                                {"huge.exr", "16384x16384 pixels of 1 channels", "values in all"}));
}

TEST(ExrFile, WriteRefusesInconsistentImages) {
  ScratchDir dir;
  ExrImage image = two_channel_image();
  image.channels[1].values.pop_back();
  EXPECT_TRUE(throws_error_with([&] { write_exr(dir / "a.exr", image); },
                                {"a.exr", "'part'", "expected 6 values"}));
  image = two_channel_image();
  image.channels[1].name = "depth";
  EXPECT_TRUE(throws_error_with([&] { write_exr(dir / "a.exr", image); }, {"listed twice"}));
  image = two_channel_image();
  image.width = 0;
  EXPECT_TRUE(throws_error_with([&] { write_exr(dir / "a.exr", image); }, {"image size"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.exr"));
  EXPECT_TRUE(
      throws_error_with([&] { write_exr(dir / "no" / "a.exr", two_channel_image()); }, {"a.exr"}));
}

TEST(ExrFile, ReadRefusesMissingCorruptAndTruncatedFiles) {
  ScratchDir dir;
  EXPECT_TRUE(
      throws_error_with([&] { read_exr(dir / "missing.exr"); }, {"missing.exr", "no such file"}));
  write_bytes(dir / "text.exr", "not an EXR file at all");
  EXPECT_TRUE(throws_error_with([&] { read_exr(dir / "text.exr"); }, {"text.exr", "OpenEXR"}));
  write_exr(dir / "whole.exr", two_channel_image());
  const std::string bytes = read_text(dir / "whole.exr");
  write_bytes(dir / "cut.exr", bytes.substr(0, bytes.size() - 20));
  EXPECT_TRUE(throws_error_with([&] { read_exr(dir / "cut.exr"); }, {"cut.exr", "OpenEXR"}));
}

}  // namespace
}  // namespace smplsynth::io
