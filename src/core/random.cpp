#include "smplsynth/core/random.hpp"

#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

namespace smplsynth {
namespace {

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// FNV-1a, so that a purpose label becomes part of the key.
std::uint64_t hash_label(std::string_view label) {
  std::uint64_t hash = 0xCBF29CE484222325ull;
  for (const char c : label)
    hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
  return hash;
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::string_view purpose, std::uint64_t index)
    : key_(mix64(mix64(mix64(seed) ^ hash_label(purpose)) + index * kGolden)) {}

std::uint64_t RandomStream::next_u64() {
  return mix64(key_ + (++counter_) * kGolden);
}

std::uint64_t RandomStream::below(std::uint64_t n) {
  __extension__ using Wide = unsigned __int128;
  return static_cast<std::uint64_t>((static_cast<Wide>(next_u64()) * n) >> 64);
}

double RandomStream::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

double RandomStream::uniform(double lo, double hi) {
  return lo + (hi - lo) * uniform();
}

double RandomStream::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void random_permutation(RandomStream& stream, std::span<std::int32_t> permutation) {
  std::iota(permutation.begin(), permutation.end(), 0);
  for (std::size_t i = permutation.size(); i > 1; --i)
    std::swap(permutation[i - 1], permutation[stream.below(i)]);
}

}  // namespace smplsynth
