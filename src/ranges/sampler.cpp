// The sampler's generator is documented in sampler.hpp. This file is compiled with
// -ffp-contract=off (CMakeLists.txt) so that lo + (hi − lo)·u rounds the same on every platform.
#include "smplsynth/ranges/sampler.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/ranges/clamp.hpp"

namespace smplsynth::ranges {
namespace {

// [0, 1) from the top 53 bits: exact.
double unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// x = lo + (hi − lo)·u, rounded to float and kept inside the bound's float interval.
float uniform_in(const Bound& bound, std::uint64_t bits) {
  const FloatInterval interval = float_interval(bound);
  if (interval.lo == interval.hi) return interval.lo;
  const double x = bound.lo + (bound.hi - bound.lo) * unit_interval(bits);
  return std::clamp(static_cast<float>(x), interval.lo, interval.hi);
}

// The natural logarithm of x > 0 (finite) from IEEE basic operations only: x = m·2^e with m in
// [√½, √2) by bit manipulation, then ln m = 2·atanh(s), s = (m − 1)/(m + 1), |s| ≤ 0.1716, by its
// series to s²³ (the next term is below 1e-18 relative), and ln x = e·ln 2 + ln m. Accurate to a
// few ulp, and the same bits everywhere.
double portable_log(double x) {
  std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  int exponent = static_cast<int>((bits >> 52) & 0x7FF);
  if (exponent == 0) {  // subnormal: scale into the normal range first (exact)
    x *= 0x1.0p54;
    bits = std::bit_cast<std::uint64_t>(x);
    exponent = static_cast<int>((bits >> 52) & 0x7FF) - 54;
  }
  exponent -= 1023;
  double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);
  if (m > 1.4142135623730951) {
    m *= 0.5;
    ++exponent;
  }
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  double series = 1.0 / 23.0;
  for (int n = 21; n >= 1; n -= 2)
    series = 1.0 / n + s2 * series;
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1, kLn2Lo = 0x1.ef35793c76730p-45;
  const double e = static_cast<double>(exponent);
  return e * kLn2Hi + (e * kLn2Lo + 2.0 * s * series);
}

// One standard normal value from Marsaglia's polar method; consumes pairs of draws until one is
// accepted. sqrt is IEEE-exact, the log is portable_log, so the result is platform-independent.
// The method gives two values per accepted pair; only the first is used so that value i depends
// only on the draws before it.
double polar_normal(RandomStream& random) {
  for (;;) {
    const double u = 2.0 * unit_interval(random.next_u64()) - 1.0;
    const double v = 2.0 * unit_interval(random.next_u64()) - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * portable_log(s) / s);
  }
}

std::string purpose(const char* what, std::uint64_t stream) {
  return std::string("ranges.") + what + "." + std::to_string(stream);
}

}  // namespace

Eigen::Vector3d rotation_to_axis_angle(const Eigen::Matrix3d& rotation) {
  // 1. Unit quaternion (Eigen uses Shepperd's method: the largest of w, x, y, z first), w ≥ 0.
  Eigen::Quaterniond q(rotation);
  q.normalize();
  Eigen::Vector3d v = q.vec();
  double w = q.w();
  if (w < 0.0) {
    v = -v;
    w = -w;
  }
  // 2. θ = 2·atan2(|v|, w) ∈ [0, π]; ω = θ·v/|v|. For |v| < 1e-8, θ/|v| = 2/w·(1 + O(|v|²)) with
  //    w ≈ 1, so 2v/w is exact to double precision.
  const double n = v.norm();
  if (n < 1e-8) return (2.0 / w) * v;
  return (2.0 * std::atan2(n, w) / n) * v;
}

Eigen::Vector3d euler_xyz_to_axis_angle(const Eigen::Vector3d& euler) {
  return rotation_to_axis_angle(euler_xyz_to_rotation(euler));
}

Sampler::Sampler(RangeTable table)
    : table_(std::move(table)), tie_of_(3 * std::size_t(table_.joint_count()), -1) {
  const int components = 3 * table_.joint_count();
  tie_slot_.reserve(table_.ties.size());
  for (std::size_t t = 0; t < table_.ties.size(); ++t) {
    int first = components;
    for (const Component& member : table_.ties[t].members) {
      const int slot = 3 * member.joint + member.axis;
      if (member.joint < 0 || member.joint >= table_.joint_count() || member.axis < 0 ||
          member.axis > 2)
        fail(table_.source.string(), "tie '" + table_.ties[t].name + "': member out of range");
      tie_of_[slot] = static_cast<int>(t);
      first = std::min(first, slot);
    }
    tie_slot_.push_back(first);
  }
}

void Sampler::pose(std::uint64_t seed, std::uint64_t stream, std::uint64_t k,
                   std::span<float> pose) const {
  const int components = 3 * table_.joint_count();
  if (static_cast<int>(pose.size()) != components)
    fail("Sampler::pose", "expected room for " + std::to_string(components) + " values (3J), got " +
                              std::to_string(pose.size()));
  // 1. The 3J slots.
  RandomStream random(seed, purpose("pose", stream), k);
  std::vector<std::uint64_t> slots(static_cast<std::size_t>(components));
  for (std::uint64_t& slot : slots)
    slot = random.next_u64();
  // 2. Each component from its own slot, or its tie's.
  for (int c = 0; c < components; ++c) {
    const Bound& bound = table_.bounds[c / 3][c % 3];
    const int tie = tie_of_[c];
    pose[c] = uniform_in(bound, slots[tie < 0 ? c : tie_slot_[tie]]);
  }
  // 3. Euler-xyz: each joint's angles to axis-angle.
  if (table_.representation == Representation::kAxisAngle) return;
  for (int j = 0; j < table_.joint_count(); ++j) {
    const Eigen::Vector3d euler(pose[3 * j], pose[3 * j + 1], pose[3 * j + 2]);
    const Eigen::Vector3d omega = euler_xyz_to_axis_angle(euler);
    for (int a = 0; a < 3; ++a)
      pose[3 * j + a] = static_cast<float>(omega[a]) + 0.0f;  // no −0
  }
}

void Sampler::betas(std::uint64_t seed, std::uint64_t stream, std::uint64_t k,
                    std::span<float> betas) const {
  const BetaDistribution& d = table_.betas;
  if (static_cast<int>(betas.size()) != d.count)
    fail("Sampler::betas", "expected room for " + std::to_string(d.count) + " betas, got " +
                               std::to_string(betas.size()));
  RandomStream random(seed, purpose("betas", stream), k);
  for (float& beta : betas) {
    double x = 0.0;
    if (d.kind == BetaDistribution::Kind::kUniform)
      x = d.lo + (d.hi - d.lo) * unit_interval(random.next_u64());
    else
      x = d.mean + d.stddev * polar_normal(random);
    float value = static_cast<float>(x);
    // Uniform is [lo, hi): rounding to float must not reach hi.
    if (d.kind == BetaDistribution::Kind::kUniform && value >= d.hi && d.hi > d.lo) {
      const FloatInterval interval = float_interval({d.lo, d.hi});
      value = interval.hi < d.hi ? interval.hi
                                 : std::max(interval.lo, std::nextafter(interval.hi, -INFINITY));
    }
    if (d.clamp) {
      const FloatInterval interval = float_interval(*d.clamp);
      value = std::clamp(value, interval.lo, interval.hi);
    }
    beta = value;
  }
}

SampledBodies sample_bodies(const Sampler& sampler, std::uint64_t seed, std::uint64_t stream,
                            std::int64_t B) {
  SMPLSYNTH_CHECK(B >= 0);
  const std::int64_t K = sampler.table().betas.count;
  const std::int64_t P = 3 * sampler.table().joint_count();
  SampledBodies bodies{RowMatrixXf(B, K), RowMatrixXf(B, P)};
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < B; ++k) {
    sampler.betas(seed, stream, std::uint64_t(k),
                  std::span<float>(bodies.betas.row(k).data(), std::size_t(K)));
    sampler.pose(seed, stream, std::uint64_t(k),
                 std::span<float>(bodies.pose.row(k).data(), std::size_t(P)));
  }
  return bodies;
}

}  // namespace smplsynth::ranges
