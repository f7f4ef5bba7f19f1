// io::base64 against the test vectors of RFC 4648 §10.
#include "smplsynth/io/base64.hpp"

#include <gtest/gtest.h>

#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

TEST(Base64, Rfc4648TestVectors) {
  const std::pair<std::string, std::string> vectors[] = {
      {"", ""},         {"f", "Zg=="},        {"fo", "Zm8="},        {"foo", "Zm9v"},
      {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="}, {"foobar", "Zm9vYmFy"}};
  for (const auto& [text, encoded] : vectors)
    EXPECT_EQ(base64(testing::as_span(text)), encoded) << text;
}

TEST(Base64, EveryByteValue) {
  std::string bytes;
  for (int b = 0; b < 256; ++b)
    bytes += char(b);
  const std::string encoded = base64(testing::as_span(bytes));
  EXPECT_EQ(encoded.size(), 344u);  // ⌈256 / 3⌉ · 4
  EXPECT_EQ(encoded.substr(0, 8), "AAECAwQF");
  EXPECT_EQ(encoded.substr(encoded.size() - 8), "/P3+/w==");
}

}  // namespace
}  // namespace smplsynth::io
