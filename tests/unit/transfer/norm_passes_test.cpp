// Tests for src/transfer/norm_passes.hpp: the instance-norm statistics and the fused passes
// against their definitions evaluated in double.
#include "transfer/norm_passes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "smplsynth/core/aligned_buffer.hpp"
#include "smplsynth/core/random.hpp"

namespace smplsynth::transfer::detail {
namespace {

constexpr int kN = 333;  // not a multiple of 16
constexpr std::ptrdiff_t kLd = 336;

AlignedFloats random_rows(int rows, std::uint64_t seed, double offset) {
  AlignedFloats out(rows * kLd);
  RandomStream random(seed, "norm-test", 0);
  for (int r = 0; r < rows; ++r)
    for (int v = 0; v < kN; ++v)
      out.data()[r * kLd + v] = static_cast<float>(offset + r + 3.0 * random.normal());
  return out;
}

TEST(NormPasses, InstanceNormGivesZeroMeanUnitVariance) {
  // A row whose mean is large against its spread, as after a layer with a big bias.
  AlignedFloats x = random_rows(4, 1, 100.0);
  instance_norm_relu(x.data(), kLd, 4, kN);  // in place: relu(IN(x))
  AlignedFloats raw = random_rows(4, 1, 100.0);
  for (int r = 0; r < 4; ++r) {
    const NormCoefficients norm = instance_norm_coefficients(raw.data() + r * kLd, kN);
    double mean = 0, var = 0;
    for (int v = 0; v < kN; ++v)
      mean += (raw.data()[r * kLd + v] - double(norm.mean)) * norm.scale / kN;
    for (int v = 0; v < kN; ++v)
      var += std::pow((raw.data()[r * kLd + v] - double(norm.mean)) * norm.scale - mean, 2) / kN;
    EXPECT_NEAR(mean, 0.0, 1e-5);
    EXPECT_NEAR(var, 1.0 - 1e-5 * norm.scale * norm.scale, 1e-5);  // var/(var + eps)
    for (int v = 0; v < kN; ++v)
      EXPECT_FLOAT_EQ(x.data()[r * kLd + v],
                      std::max(0.0f, (raw.data()[r * kLd + v] - norm.mean) * norm.scale));
  }
}

TEST(NormPasses, MaxOfNormalisedRowsIsTheNormalisedMax) {
  AlignedFloats x = random_rows(3, 2, -5.0);
  std::vector<float> pooled(3);
  instance_norm_relu_max(x.data(), kLd, 3, kN, pooled.data());
  instance_norm_relu(x.data(), kLd, 3, kN);
  for (int r = 0; r < 3; ++r)
    EXPECT_EQ(pooled[r], *std::max_element(x.data() + r * kLd, x.data() + r * kLd + kN));
}

TEST(NormPasses, SpadainMatchesItsDefinition) {
  const int C = 5;
  AlignedFloats x = random_rows(C, 3, 2.0), id_rows = random_rows(3, 4, 0.0);
  const IdentityRows id{id_rows.data(), id_rows.data() + kLd, id_rows.data() + 2 * kLd, kN};
  std::vector<Modulation> m1(C), m2(C);
  RandomStream random(5, "norm-test", 1);
  for (int c = 0; c < C; ++c)
    for (int k = 0; k < 4; ++k) {
      m1[c].gamma[k] = float(random.normal());
      m1[c].beta[k] = float(random.normal());
      m2[c].gamma[k] = float(random.normal());
      m2[c].beta[k] = float(random.normal());
    }
  for (const bool normalize : {true, false}) {
    AlignedFloats first(C * kLd), second(C * kLd);
    spadain_relu_pair(x.data(), kLd, C, id, m1.data(), m2.data(), normalize, first.data(),
                      second.data());
    for (int c = 0; c < C; ++c) {
      const float* row = x.data() + c * kLd;
      double mean = 0, var = 0;
      for (int v = 0; v < kN; ++v)
        mean += row[v] / double(kN);
      for (int v = 0; v < kN; ++v)
        var += (row[v] - mean) * (row[v] - mean) / kN;
      for (int v = 0; v < kN; ++v) {
        const double xn = normalize ? (row[v] - mean) / std::sqrt(var + 1e-5) : row[v];
        const auto expect = [&](const Modulation& m) {
          const double p[3] = {id.x[v], id.y[v], id.z[v]};
          const double g = m.gamma[0] * p[0] + m.gamma[1] * p[1] + m.gamma[2] * p[2] + m.gamma[3];
          const double b = m.beta[0] * p[0] + m.beta[1] * p[1] + m.beta[2] * p[2] + m.beta[3];
          return std::max(0.0, g * xn + b);
        };
        EXPECT_NEAR(first.data()[c * kLd + v], expect(m1[c]), 1e-4);
        EXPECT_NEAR(second.data()[c * kLd + v], expect(m2[c]), 1e-4);
      }
    }
  }
}

}  // namespace
}  // namespace smplsynth::transfer::detail
