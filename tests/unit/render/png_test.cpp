// Tests for smplsynth/render/png.hpp. Files are read back with libpng's own reader (the
// simplified png_image API, support/png_reader.hpp) and their first bytes checked against the PNG
// spec: the 8-byte signature, then the IHDR chunk (length 13, "IHDR", width and height big-endian,
// bit depth 8, colour type 2 = RGB).
#include "smplsynth/render/png.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "support/png_reader.hpp"
#include "support/test_data.hpp"

namespace smplsynth::render {
namespace {

using smplsynth::testing::read_png;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

// An H×W test pattern: red rises along x, green along y, blue is the parity.
std::vector<std::uint8_t> pattern(int width, int height) {
  std::vector<std::uint8_t> rgb(3 * std::size_t(width) * std::size_t(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* pixel = &rgb[3 * (std::size_t(y) * width + x)];
      pixel[0] = std::uint8_t(x * 40);
      pixel[1] = std::uint8_t(y * 60);
      pixel[2] = std::uint8_t((x + y) % 2 * 255);
    }
  return rgb;
}

std::vector<std::string> entries(const std::filesystem::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    names.push_back(entry.path().filename().string());
  return names;
}

TEST(WritePng, RoundTripsThroughLibpng) {
  const ScratchDir dir;
  const auto rgb = pattern(5, 3);
  write_png(dir / "picture.png", 5, 3, rgb);
  const RgbImage back = read_png(dir / "picture.png");
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, rgb);
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"picture.png"});  // no temporary left
}

TEST(WritePng, StartsWithTheSignatureAndIhdr) {
  const ScratchDir dir;
  write_png(dir / "wide.png", 300, 2, pattern(300, 2));
  const std::string bytes = smplsynth::testing::read_text(dir / "wide.png");
  ASSERT_GE(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(8, 8), std::string("\0\0\0\x0dIHDR", 8));
  EXPECT_EQ(bytes.substr(16, 8), std::string("\0\0\x01\x2c\0\0\0\x02", 8));  // 300, 2
  EXPECT_EQ(bytes[24], 8);                                                   // bit depth
  EXPECT_EQ(bytes[25], 2);                                                   // RGB
}

TEST(WritePng, ReplacesAnExistingFile) {
  const ScratchDir dir;
  smplsynth::testing::write_bytes(dir / "old.png", "not a picture");
  write_png(dir / "old.png", 2, 2, pattern(2, 2));
  EXPECT_EQ(read_png(dir / "old.png").rgb, pattern(2, 2));
}

TEST(WritePng, UnwritablePathNamesTheFileAndLeavesNothing) {
  const ScratchDir dir;
  const auto target = dir / "missing" / "picture.png";
  EXPECT_TRUE(throws_error_with([&] { write_png(target, 2, 2, pattern(2, 2)); },
                                {target.string(), "cannot create"}));
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(WritePng, TargetThatIsADirectoryLeavesNoTemporary) {
  const ScratchDir dir;
  std::filesystem::create_directory(dir / "taken");
  EXPECT_TRUE(throws_error_with([&] { write_png(dir / "taken", 2, 2, pattern(2, 2)); },
                                {(dir / "taken").string(), "cannot rename", "into place"}));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"taken"});
  EXPECT_TRUE(std::filesystem::is_directory(dir / "taken"));
}

TEST(WritePng, SizeMismatchNamesTheFileAndWritesNothing) {
  const ScratchDir dir;
  EXPECT_TRUE(throws_error_with([&] { write_png(dir / "short.png", 3, 3, pattern(3, 2)); },
                                {"short.png", "expected 27 RGB bytes", "got 18"}));
  EXPECT_TRUE(throws_error_with([&] { write_png(dir / "empty.png", 0, 3, {}); },
                                {"empty.png", "positive image size"}));
  EXPECT_TRUE(entries(dir.path()).empty());
}

}  // namespace
}  // namespace smplsynth::render
