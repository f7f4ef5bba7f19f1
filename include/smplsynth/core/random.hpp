// Counter-based random streams (docs/design.md §3, determinism).
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace smplsynth {

// A stream of random numbers keyed by (seed, purpose, index). Draw n of a stream is a pure
// function of (seed, purpose, index, n): no state is shared between samples, so output does not
// depend on thread count, batch size, shard size or the order in which samples are made.
// The mixing function is SplitMix64's finaliser (Steele, Lea & Flood, OOPSLA 2014) applied to a
// Weyl sequence; it passes BigCrush when used this way.
class RandomStream {
 public:
  // purpose: a short label ("betas", "pose", "bench-model"), hashed into the key.
  RandomStream(std::uint64_t seed, std::string_view purpose, std::uint64_t index);

  std::uint64_t next_u64();
  // Uniform integer in [0, n), n > 0, from one draw (the high word of draw × n: exact integer
  // arithmetic, the same on every platform; bias < n / 2⁶⁴).
  std::uint64_t below(std::uint64_t n);
  // Uniform in [0, 1), 53 random bits.
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi);
  // Standard normal (Box–Muller; uses two uniform draws).
  double normal();

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

// Fills `permutation` (V entries) with a uniform random permutation of 0..V−1: the identity,
// then a Fisher–Yates shuffle (Durstenfeld's form) with one stream.below() draw per step.
void random_permutation(RandomStream& stream, std::span<std::int32_t> permutation);

}  // namespace smplsynth
