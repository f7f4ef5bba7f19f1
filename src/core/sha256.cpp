#include "smplsynth/core/sha256.hpp"

#include <openssl/evp.h>

#include <array>
#include <fstream>
#include <memory>

#include "smplsynth/core/error.hpp"

namespace smplsynth {
namespace {

// Owns one OpenSSL digest context; OpenSSL failures become Errors here and only here.
class Sha256Context {
 public:
  Sha256Context() : context_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!context_ || EVP_DigestInit_ex(context_.get(), EVP_sha256(), nullptr) != 1)
      fail("sha256", "cannot initialise the OpenSSL digest");
  }
  void update(const void* data, std::size_t size) {
    if (EVP_DigestUpdate(context_.get(), data, size) != 1) fail("sha256", "digest update failed");
  }
  std::string hex_digest() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(context_.get(), digest.data(), &length) != 1)
      fail("sha256", "digest final failed");
    static constexpr char kHex[] = "0123456789abcdef";
    std::string text;
    for (unsigned int i = 0; i < length; ++i) {
      text.push_back(kHex[digest[i] >> 4]);
      text.push_back(kHex[digest[i] & 15]);
    }
    return text;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context_;
};

}  // namespace

std::string sha256_hex(std::span<const std::byte> bytes) {
  Sha256Context context;
  context.update(bytes.data(), bytes.size());
  return context.hex_digest();
}

std::string sha256_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "cannot open for reading");
  Sha256Context context;
  std::array<char, 1 << 16> block{};
  while (in) {
    in.read(block.data(), block.size());
    context.update(block.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) fail(path.string(), "read error");
  return context.hex_digest();
}

}  // namespace smplsynth
