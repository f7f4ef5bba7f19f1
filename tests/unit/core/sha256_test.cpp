// Tests for smplsynth/core/sha256.hpp against the FIPS 180-2 test vectors.
#include "smplsynth/core/sha256.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "support/test_data.hpp"

namespace smplsynth {
namespace {

using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;
using smplsynth::testing::write_bytes;

std::string sha256_of(std::string_view text) {
  return sha256_hex(std::as_bytes(std::span(text.data(), text.size())));
}

TEST(Sha256, Fips180TestVectors) {
  EXPECT_EQ(sha256_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, MillionAs) {
  const std::string text(1000000, 'a');
  EXPECT_EQ(sha256_of(text), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileDigestEqualsDigestOfItsBytes) {
  ScratchDir dir;
  // Larger than one 64 KiB read block, and not a multiple of it, with every byte value.
  std::string bytes;
  for (int i = 0; i < 200000; ++i)
    bytes.push_back(static_cast<char>((i * 131 + i / 7) & 0xFF));
  write_bytes(dir / "blob.bin", bytes);
  EXPECT_EQ(sha256_file(dir / "blob.bin"), sha256_of(bytes));

  write_bytes(dir / "empty.bin", "");
  EXPECT_EQ(sha256_file(dir / "empty.bin"), sha256_of(""));

  write_bytes(dir / "abc.txt", "abc");
  EXPECT_EQ(sha256_file(dir / "abc.txt"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, MissingFileIsAnErrorNamingIt) {
  ScratchDir dir;
  const auto missing = dir / "no-such-file.bin";
  EXPECT_TRUE(throws_error_with([&] { sha256_file(missing); }, {missing.string()}));
}

TEST(Sha256, DirectoryIsAnErrorNamingIt) {
  ScratchDir dir;
  EXPECT_TRUE(throws_error_with([&] { sha256_file(dir.path()); }, {dir.path().string()}));
}

}  // namespace
}  // namespace smplsynth
