// Tests for smplsynth/ranges/sampler.hpp: bounds, ties, determinism, uniformity, Euler angles.
#include "smplsynth/ranges/sampler.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <vector>

#include "smplsynth/body/rotation.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/ranges/clamp.hpp"
#include "support/range_bounds.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

using smplsynth::testing::degrees;
using smplsynth::testing::kDegree;
using Pose = std::array<float, 72>;

// A table like the NPT generator's (docs/design.md §5): some joints, a spine tie, a collar/shoulder
// tie, feet fixed, betas uniform in [−4, 4).
RangeTable npt_like_table() {
  RangeTable t;
  t.name = "test";
  const auto set = [&t](int joint, Bound x, Bound y, Bound z) {
    t.listed[joint] = true;
    t.bounds[joint] = {x, y, z};
  };
  set(0, degrees(-2, 2), degrees(-2, 2), degrees(-2, 2));   // pelvis
  set(1, degrees(-90, 0), degrees(0, 0), degrees(0, 40));   // left_hip
  set(2, degrees(-90, 0), degrees(0, 0), degrees(-40, 0));  // right_hip
  for (const int spine : {3, 6, 9})
    set(spine, degrees(-1, 1), degrees(-1, 1), degrees(-1, 1));
  set(4, degrees(0, 100), degrees(0, 0), degrees(0, 0));  // left_knee
  set(10, degrees(0, 0), degrees(0, 0), degrees(0, 0));   // left_foot, fixed
  set(11, degrees(0.3, 0.3), degrees(0, 0),
      degrees(0, 0));  // right_foot, fixed at a non-float value
  set(13, degrees(0, 0), degrees(-30, 30), degrees(-30, 30));  // left_collar
  set(16, degrees(0, 0), degrees(-30, 30), degrees(-30, 30));  // left_shoulder
  set(18, degrees(0, 0), degrees(-60, 0), degrees(0, 0));      // left_elbow
  Tie spine{"spine", {}};
  for (const int j : {3, 6, 9})
    for (int a = 0; a < 3; ++a)
      spine.members.push_back({j, a});
  t.ties.push_back(spine);
  t.ties.push_back({"left_arm_y", {{13, 1}, {16, 1}}});
  t.ties.push_back({"left_arm_z", {{16, 2}, {13, 2}}});  // first member is not the lowest slot
  return t;
}

RangeTable euler_table() {
  RangeTable t = npt_like_table();
  t.representation = Representation::kEulerXyz;
  t.bounds[20] = {degrees(-80, 80), degrees(-85, 85),
                  degrees(-170, 170)};  // left_wrist: large angles
  t.listed[20] = true;
  return t;
}

Pose draw(const Sampler& s, std::uint64_t seed, std::uint64_t stream, std::uint64_t k) {
  Pose p;
  s.pose(seed, stream, k, p);
  return p;
}

std::vector<std::uint32_t> bits(const Pose& p) {
  std::vector<std::uint32_t> b;
  for (const float v : p)
    b.push_back(std::bit_cast<std::uint32_t>(v));
  return b;
}

// The Kolmogorov–Smirnov statistic of `x` against the CDF `cdf`.
template <typename Cdf>
double ks_statistic(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}

TEST(Sampler, SamplesStayWithinBoundsAndTiesAreEqual) {
  const RangeTable table = npt_like_table();
  const Sampler sampler(table);
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const Pose p = draw(sampler, 11, 0, k);
    for (int c = 0; c < 72; ++c) {
      const Bound b = table.bounds[c / 3][c % 3];
      if (b.fixed()) {
        ASSERT_EQ(p[c], float_interval(b).lo) << c;
      } else {
        ASSERT_GE(p[c], b.lo) << c;
        ASSERT_LE(p[c], b.hi) << c;
      }
      if (!table.listed[c / 3]) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(p[c]), 0u) << c;
      }
    }
    for (const Tie& tie : table.ties)
      for (const Component& m : tie.members)
        ASSERT_EQ(p[3 * m.joint + m.axis], p[3 * tie.members[0].joint + tie.members[0].axis])
            << tie.name;
  }
  // The fixed value that no float represents is the nearest float.
  EXPECT_EQ(draw(sampler, 11, 0, 0)[33], static_cast<float>(0.3 * kDegree));
}

TEST(Sampler, TheSameKeyGivesTheSameValuesHoweverManyAreDrawn) {
  const Sampler sampler(npt_like_table());
  std::vector<std::vector<std::uint32_t>> forward;
  for (std::uint64_t k = 0; k < 300; ++k)
    forward.push_back(bits(draw(sampler, 5, 2, k)));
  for (std::uint64_t k = 300; k-- > 0;)
    EXPECT_EQ(bits(draw(sampler, 5, 2, k)), forward[k]);
  EXPECT_EQ(bits(draw(Sampler(npt_like_table()), 5, 2, 123)), forward[123]);
  EXPECT_NE(bits(draw(sampler, 5, 3, 123)), forward[123]);  // stream
  EXPECT_NE(bits(draw(sampler, 6, 2, 123)), forward[123]);  // seed
  EXPECT_NE(forward[0], forward[1]);                        // index

  std::vector<float> a(10), b(10), prefix(4);
  sampler.betas(5, 2, 9, a);
  sampler.betas(5, 2, 9, b);
  EXPECT_EQ(a, b);
  RangeTable four = npt_like_table();
  four.betas.count = 4;
  Sampler(four).betas(5, 2, 9, prefix);  // the first values do not depend on K
  EXPECT_TRUE(std::equal(prefix.begin(), prefix.end(), a.begin()));
}

TEST(Sampler, ResultsDoNotDependOnTheThreadCount) {
  const Sampler sampler(npt_like_table());
  const Sampler euler(euler_table());
  const int n = 2000;
  const auto run = [&](int threads) {
    set_thread_count(threads);
    std::vector<Pose> poses(n), euler_poses(n);
    std::vector<float> betas(n * 10);
#pragma omp parallel for schedule(dynamic, 7)
    for (int k = 0; k < n; ++k) {
      sampler.pose(1, 0, k, poses[k]);
      euler.pose(1, 0, k, euler_poses[k]);
      sampler.betas(1, 0, k, std::span<float>(betas.data() + 10 * k, 10));
    }
    return std::make_tuple(poses, euler_poses, betas);
  };
  const auto one = run(1);
  const auto two = run(2);
  set_thread_count(0);
  EXPECT_TRUE(std::get<0>(one) == std::get<0>(two));
  EXPECT_TRUE(std::get<1>(one) == std::get<1>(two));
  EXPECT_TRUE(std::get<2>(one) == std::get<2>(two));
}

TEST(Sampler, ChangingOneJointsBoundLeavesTheOthersAlone) {
  RangeTable changed = npt_like_table();
  changed.bounds[4][0] = degrees(0, 10);  // left_knee
  const Pose a = draw(Sampler(npt_like_table()), 3, 0, 17), b = draw(Sampler(changed), 3, 0, 17);
  for (int c = 0; c < 72; ++c)
    if (c / 3 != 4) {
      EXPECT_EQ(a[c], b[c]) << c;
    }
  EXPECT_NE(a[12], b[12]);
}

TEST(Sampler, DrawsAreUniformByKolmogorovSmirnov) {
  const RangeTable table = npt_like_table();
  const Sampler sampler(table);
  const int n = 100000;
  const double critical = 1.63 / std::sqrt(static_cast<double>(n));  // 1% level
  std::vector<double> knee, spine, elbow, beta;
  std::vector<float> betas(10);
  for (int k = 0; k < n; ++k) {
    const Pose p = draw(sampler, 2024, 0, k);
    knee.push_back(p[12]);
    spine.push_back(p[9]);
    elbow.push_back(p[55]);
    sampler.betas(2024, 0, k, betas);
    beta.push_back(betas[3]);
  }
  const auto uniform_cdf = [](Bound b) {
    return [b](double x) { return std::clamp((x - b.lo) / (b.hi - b.lo), 0.0, 1.0); };
  };
  EXPECT_LT(ks_statistic(knee, uniform_cdf(table.bounds[4][0])), critical);
  EXPECT_LT(ks_statistic(spine, uniform_cdf(table.bounds[3][0])), critical);
  EXPECT_LT(ks_statistic(elbow, uniform_cdf(table.bounds[18][1])), critical);
  EXPECT_LT(ks_statistic(beta, uniform_cdf({-4.0, 4.0})), critical);
  for (const double b : beta)
    ASSERT_TRUE(b >= -4.0 && b < 4.0) << b;

  RangeTable normal = table;
  normal.betas.kind = BetaDistribution::Kind::kNormal;
  normal.betas.mean = 0.5;
  normal.betas.stddev = 2.0;
  const Sampler normal_sampler(normal);
  std::vector<double> z;
  for (int k = 0; k < n; ++k) {
    normal_sampler.betas(2024, 0, k, betas);
    z.push_back(betas[k % 10]);
  }
  EXPECT_LT(ks_statistic(
                z, [](double x) { return 0.5 * std::erfc(-(x - 0.5) / (2.0 * std::sqrt(2.0))); }),
            critical);
}

TEST(Sampler, BetasAreClampedAndSizeChecked) {
  RangeTable table = npt_like_table();
  table.betas.kind = BetaDistribution::Kind::kNormal;
  table.betas.stddev = 3.0;
  table.betas.clamp = Bound{-1.0, 1.0};
  table.betas.count = 8;
  const Sampler sampler(table);
  std::vector<float> betas(8);
  int at_bound = 0;
  for (int k = 0; k < 1000; ++k) {
    sampler.betas(0, 0, k, betas);
    for (const float b : betas) {
      ASSERT_TRUE(b >= -1.0f && b <= 1.0f) << b;
      at_bound += std::abs(b) == 1.0f;
    }
  }
  EXPECT_GT(at_bound, 1000);  // ~74% of N(0, 3) lies beyond ±1
  std::vector<float> wrong(10);
  EXPECT_TRUE(smplsynth::testing::throws_error_with([&] { sampler.betas(0, 0, 0, wrong); },
                                                    {"8 betas", "got 10"}));
}

TEST(Sampler, EulerSamplesConvertToTheirRotation) {
  const RangeTable table = euler_table();
  const Sampler sampler(table);
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const Pose p = draw(sampler, 8, 1, k);
    for (int j = 0; j < 24; ++j) {
      const Eigen::Vector3d omega(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
      ASSERT_LE(omega.norm(), std::numbers::pi + 1e-6);
      const Eigen::Vector3d e = rotation_to_euler_xyz(body::rodrigues(omega));
      for (int a = 0; a < 3; ++a) {
        const Bound b = table.bounds[j][a];
        ASSERT_GE(e[a], b.lo - 1e-5) << j << " " << a;
        ASSERT_LE(e[a], b.hi + 1e-5) << j << " " << a;
      }
    }
    // Unlisted joints are exactly 0, and a joint whose angles all are 0 too.
    for (const int c : {3 * 15, 3 * 15 + 1, 3 * 10 + 2})
      ASSERT_EQ(std::bit_cast<std::uint32_t>(p[c]), 0u);
  }
}

TEST(Sampler, EulerToAxisAngleIsRobustNearZeroAndPi) {
  const std::vector<Eigen::Vector3d> cases = {{0, 0, 0},
                                              {1e-12, 0, 0},
                                              {1e-9, -2e-9, 3e-9},
                                              {1e-5, 0, 0},
                                              {std::numbers::pi, 0, 0},
                                              {0, 0, std::numbers::pi},
                                              {std::numbers::pi - 1e-9, 0, 0},
                                              {0.3, -1.2, 2.9},
                                              {std::numbers::pi, std::numbers::pi / 2 - 1e-7, 0.2},
                                              {-3.0, 0.1, 3.1}};
  for (const Eigen::Vector3d& e : cases) {
    const Eigen::Vector3d omega = euler_xyz_to_axis_angle(e);
    ASSERT_TRUE(omega.allFinite());
    EXPECT_LE(omega.norm(), std::numbers::pi + 1e-12);
    EXPECT_LT((body::rodrigues(omega) - euler_xyz_to_rotation(e)).cwiseAbs().maxCoeff(), 1e-12)
        << e.transpose();
  }
  EXPECT_EQ(euler_xyz_to_axis_angle({0, 0, 0}), Eigen::Vector3d::Zero());
  // Tiny angles keep full relative precision.
  EXPECT_NEAR(euler_xyz_to_axis_angle({1e-12, 0, 0}).x(), 1e-12, 1e-26);
  EXPECT_NEAR(euler_xyz_to_axis_angle({std::numbers::pi, 0, 0}).norm(), std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace smplsynth::ranges
