// Tests for smplsynth/core/random.hpp: counter-based streams keyed by (seed, purpose, index).
#include "smplsynth/core/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace smplsynth {
namespace {

std::vector<std::uint64_t> draws(std::uint64_t seed, std::string_view purpose, std::uint64_t index,
                                 int count) {
  RandomStream stream(seed, purpose, index);
  std::vector<std::uint64_t> out;
  for (int i = 0; i < count; ++i)
    out.push_back(stream.next_u64());
  return out;
}

TEST(RandomStream, SameKeyGivesTheSameSequence) {
  EXPECT_EQ(draws(42, "betas", 7, 100), draws(42, "betas", 7, 100));
  RandomStream a(1, "pose", 0), b(1, "pose", 0);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(a.uniform(), b.uniform());
    EXPECT_EQ(a.normal(), b.normal());
  }
}

TEST(RandomStream, DifferentKeysGiveDifferentSequences) {
  const auto base = draws(42, "betas", 7, 16);
  EXPECT_NE(base, draws(42, "betas", 8, 16));  // index
  EXPECT_NE(base, draws(42, "pose", 7, 16));   // purpose
  EXPECT_NE(base, draws(43, "betas", 7, 16));  // seed
  EXPECT_NE(draws(0, "", 0, 16), draws(0, "", 1, 16));
  // No shifted overlap between neighbouring indices: stream 8 is not stream 7 one draw later.
  const auto next = draws(42, "betas", 8, 17);
  EXPECT_NE(std::vector<std::uint64_t>(next.begin() + 1, next.end()), base);
  EXPECT_NE(std::vector<std::uint64_t>(base.begin() + 1, base.end()),
            std::vector<std::uint64_t>(next.begin(), next.begin() + 15));
}

TEST(RandomStream, DrawsWithinAStreamDiffer) {
  const auto values = draws(5, "x", 0, 1000);
  for (std::size_t i = 1; i < values.size(); ++i)
    EXPECT_NE(values[i], values[i - 1]);
}

TEST(RandomStream, UniformIsInUnitIntervalWithMeanOneHalf) {
  constexpr int kCount = 100000;
  RandomStream stream(2024, "uniform-test", 3);
  double sum = 0.0, sum_squares = 0.0;
  double low = 1.0, high = 0.0;
  for (int i = 0; i < kCount; ++i) {
    const double u = stream.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_squares += u * u;
    low = std::min(low, u);
    high = std::max(high, u);
  }
  // Uniform(0,1): mean 1/2, variance 1/12. The sample mean has σ = sqrt(1/12 / n); allow 5σ.
  const double mean = sum / kCount;
  EXPECT_NEAR(mean, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kCount));
  EXPECT_NEAR(sum_squares / kCount - mean * mean, 1.0 / 12.0, 0.002);
  EXPECT_LT(low, 1e-3);
  EXPECT_GT(high, 1.0 - 1e-3);
}

TEST(RandomStream, UniformRangeStaysInRange) {
  RandomStream stream(9, "range", 0);
  for (int i = 0; i < 10000; ++i) {
    const double x = stream.uniform(-3.0, 2.0);
    ASSERT_GE(x, -3.0);
    ASSERT_LT(x, 2.0);
  }
}

TEST(RandomStream, NormalHasMeanZeroAndUnitVariance) {
  constexpr int kCount = 100000;
  RandomStream stream(77, "normal-test", 0);
  double sum = 0.0, sum_squares = 0.0;
  int beyond_two_sigma = 0;
  for (int i = 0; i < kCount; ++i) {
    const double z = stream.normal();
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum_squares += z * z;
    if (std::abs(z) > 2.0) ++beyond_two_sigma;
  }
  const double mean = sum / kCount;
  const double variance = sum_squares / kCount - mean * mean;
  // σ of the sample mean is 1/sqrt(n); the sample variance has σ ≈ sqrt(2/n) for a normal.
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(kCount));
  EXPECT_NEAR(variance, 1.0, 5.0 * std::sqrt(2.0 / kCount));
  // P(|z| > 2) = 0.0455; binomial σ of the fraction ≈ 0.00066.
  EXPECT_NEAR(static_cast<double>(beyond_two_sigma) / kCount, 0.0455, 5 * 0.00066);
}

TEST(RandomPermutation, IsAPermutationAndEveryPlaceIsUniform) {
  // Over many shuffles of 4 elements, each of the 4! orders should appear ~1/24 of the time.
  constexpr int kShuffles = 48000;
  std::vector<int> counts(256, 0);
  std::vector<std::int32_t> order(4);
  for (int n = 0; n < kShuffles; ++n) {
    RandomStream stream(5, "permutation-test", static_cast<std::uint64_t>(n));
    random_permutation(stream, order);
    std::vector<std::int32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(sorted, (std::vector<std::int32_t>{0, 1, 2, 3}));
    ++counts[order[0] * 64 + order[1] * 16 + order[2] * 4 + order[3]];
  }
  int orders = 0;
  for (const int c : counts) {
    if (c == 0) continue;
    ++orders;
    // Binomial(48000, 1/24): mean 2000, σ ≈ 44.
    EXPECT_NEAR(c, kShuffles / 24, 5 * 44);
  }
  EXPECT_EQ(orders, 24);
}

}  // namespace
}  // namespace smplsynth
