// Tests for smplsynth/ranges/clamp.hpp: projection into a table, ties, Euler angles, stats.
#include "smplsynth/ranges/clamp.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>

#include "smplsynth/body/rotation.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/ranges/sampler.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

using smplsynth::testing::kDegree;
using Pose = std::array<float, 72>;

RangeTable table(Representation representation) {
  RangeTable t;
  t.representation = representation;
  const auto set = [&t](int joint, Bound x, Bound y, Bound z) {
    t.listed[joint] = true;
    t.bounds[joint] = {x, y, z};
  };
  const auto deg = [](double lo, double hi) { return Bound{lo * kDegree, hi * kDegree}; };
  set(0, deg(-2, 2), deg(-2, 2), deg(-2, 2));
  set(1, deg(-90, 0), deg(0, 0), deg(0, 40));
  for (const int spine : {3, 6, 9})
    set(spine, deg(-1, 1), deg(-1, 1), deg(-1, 1));
  set(4, deg(0, 100), deg(0, 0), deg(0, 0));
  set(13, deg(0, 0), deg(-30, 30), deg(-30, 30));
  set(16, deg(0, 0), deg(-30, 30), deg(-30, 30));
  set(20, deg(-80, 80), deg(-85, 85), deg(-170, 170));
  t.ties.push_back({"spine_x", {{3, 0}, {6, 0}, {9, 0}}});
  t.ties.push_back({"arm_z", {{13, 2}, {16, 2}}});
  return t;
}

// Wild poses: every component uniform in ±π.
Pose wild_pose(std::uint64_t k) {
  RandomStream random(99, "clamp-test", k);
  Pose p;
  for (float& v : p)
    v = static_cast<float>(random.uniform(-std::numbers::pi, std::numbers::pi));
  return p;
}

bool same_bits(const Pose& a, const Pose& b) {
  for (int c = 0; c < 72; ++c)
    if (std::bit_cast<std::uint32_t>(a[c]) != std::bit_cast<std::uint32_t>(b[c])) return false;
  return true;
}

TEST(Clamp, FloatIntervalHoldsOnlyFloatsInsideTheBound) {
  const Bound b{-0.1, 0.7};
  const FloatInterval f = float_interval(b);
  EXPECT_GE(f.lo, b.lo);
  EXPECT_LT(std::nextafter(f.lo, -1.0f), b.lo);
  EXPECT_LE(f.hi, b.hi);
  EXPECT_GT(std::nextafter(f.hi, 1.0f), b.hi);
  const FloatInterval fixed = float_interval({0.3, 0.3});
  EXPECT_EQ(fixed.lo, 0.3f);
  EXPECT_EQ(fixed.hi, 0.3f);
  EXPECT_EQ(float_interval({1.0, 1.0}).lo, 1.0f);
}

TEST(Clamp, IsTheIdentityOnPosesInsideTheTable) {
  for (const Representation r : {Representation::kAxisAngle, Representation::kEulerXyz}) {
    const Sampler sampler(table(r));
    ClampStats stats;
    for (std::uint64_t k = 0; k < 500; ++k) {
      Pose p;
      sampler.pose(4, 0, k, p);
      const Pose before = p;
      clamp_pose(sampler.table(), p, stats);
      ASSERT_TRUE(same_bits(p, before)) << to_string(r) << " pose " << k;
    }
    EXPECT_EQ(stats.poses, 500);
    EXPECT_EQ(stats.poses_changed, 0);
    EXPECT_EQ(stats.components_changed, 0);
    EXPECT_EQ(stats.max_change, 0.0);
  }
}

TEST(Clamp, IsIdempotent) {
  for (const Representation r : {Representation::kAxisAngle, Representation::kEulerXyz}) {
    const RangeTable t = table(r);
    ClampStats first, second;
    for (std::uint64_t k = 0; k < 500; ++k) {
      Pose p = wild_pose(k);
      clamp_pose(t, p, first);
      const Pose once = p;
      clamp_pose(t, p, second);
      ASSERT_TRUE(same_bits(p, once)) << to_string(r) << " pose " << k;
    }
    EXPECT_EQ(first.poses_changed, 500);
    EXPECT_EQ(second.poses_changed, 0);
  }
}

TEST(Clamp, AxisAngleClampsEachComponentAndTiesTakeTheClampedMean) {
  const RangeTable t = table(Representation::kAxisAngle);
  Pose p{};
  p[12] = static_cast<float>(120 * kDegree);  // left_knee.x: above 100°
  p[13] = 0.25f;                           // left_knee.y: fixed at 0
  p[9] = static_cast<float>(0.5 * kDegree);   // spine1.x: tie mean of 0.5, 0.5 and 5 is 2° → 1°
  p[18] = static_cast<float>(0.5 * kDegree);
  p[27] = static_cast<float>(5.0 * kDegree);
  p[41] = static_cast<float>(10 * kDegree);  // left_collar.z with left_shoulder.z: mean 15°
  p[50] = static_cast<float>(20 * kDegree);
  p[60] = 7.0f;  // left_wrist.x
  ClampStats stats;
  clamp_pose(t, p, stats);
  EXPECT_EQ(p[12], float_interval(t.bounds[4][0]).hi);
  EXPECT_EQ(p[13], 0.0f);
  for (const int c : {9, 18, 27})
    EXPECT_EQ(p[c], float_interval(t.bounds[3][0]).hi) << c;
  EXPECT_NEAR(p[41], 15 * kDegree, 1e-6);
  EXPECT_EQ(p[41], p[50]);
  EXPECT_EQ(p[60], float_interval(t.bounds[20][0]).hi);
  EXPECT_EQ(stats.poses, 1);
  EXPECT_EQ(stats.poses_changed, 1);
  EXPECT_EQ(stats.components_changed, 8);
  EXPECT_NEAR(stats.max_change, 7.0 - 80 * kDegree, 1e-6);
  const double total =
      20 * kDegree + 0.25 + 0.5 * kDegree * 2 + 4 * kDegree + 5 * kDegree * 2 + (7.0 - 80 * kDegree);
  EXPECT_NEAR(stats.mean_change, total / 8, 1e-6);
}

TEST(Clamp, EulerRoundTrip) {
  RandomStream random(5, "euler-round-trip", 0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d e(random.uniform(-3.1, 3.1), random.uniform(-1.55, 1.55),
                            random.uniform(-3.1, 3.1));
    const Eigen::Matrix3d r = euler_xyz_to_rotation(e);
    EXPECT_LT((rotation_to_euler_xyz(r) - e).cwiseAbs().maxCoeff(), 1e-9) << e.transpose();
    // Through axis-angle (the pose's representation) and back.
    const Eigen::Vector3d omega = euler_xyz_to_axis_angle(e);
    EXPECT_LT((rotation_to_euler_xyz(body::rodrigues(omega)) - e).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Gimbal lock: only a ± c is determined, but the rotation is reproduced.
  for (const double b : {std::numbers::pi / 2, -std::numbers::pi / 2}) {
    const Eigen::Vector3d e(0.4, b, 0.3);
    const Eigen::Vector3d back = rotation_to_euler_xyz(euler_xyz_to_rotation(e));
    EXPECT_EQ(back[2], 0.0);
    EXPECT_LT((euler_xyz_to_rotation(back) - euler_xyz_to_rotation(e)).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

TEST(Clamp, EulerClampingPutsEveryJointInsideItsBox) {
  const RangeTable t = table(Representation::kEulerXyz);
  ClampStats stats;
  for (std::uint64_t k = 0; k < 500; ++k) {
    Pose p = wild_pose(k);
    clamp_pose(t, p, stats);
    for (int j = 0; j < 24; ++j) {
      const Eigen::Vector3d omega(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
      const Eigen::Vector3d e = rotation_to_euler_xyz(body::rodrigues(omega));
      for (int a = 0; a < 3; ++a) {
        // Bounds within (−π/2, π/2) for b and (−π, π) for a, c: the canonical triple is the one.
        ASSERT_GE(e[a], t.bounds[j][a].lo - kEulerTolerance) << k << " " << j << " " << a;
        ASSERT_LE(e[a], t.bounds[j][a].hi + kEulerTolerance) << k << " " << j << " " << a;
      }
    }
  }
  EXPECT_EQ(stats.poses_changed, 500);
  // A joint rotated 30° about y only, clamped to 20°, lands on 20° about y.
  RangeTable narrow = t;
  narrow.bounds[4] = {Bound{0, 0}, Bound{-20 * kDegree, 20 * kDegree}, Bound{0, 0}};
  Pose p{};
  p[13] = static_cast<float>(30 * kDegree);
  ClampStats one;
  clamp_pose(narrow, p, one);
  EXPECT_NEAR(p[13], 20 * kDegree, 1e-6);
  EXPECT_NEAR(p[12], 0.0, 1e-7);
  EXPECT_NEAR(p[14], 0.0, 1e-7);
}

TEST(Clamp, EulerTiesShareOneAngle) {
  const RangeTable t = table(Representation::kEulerXyz);
  Pose p{};
  p[41] = static_cast<float>(10 * kDegree);  // left_collar z
  p[50] = static_cast<float>(20 * kDegree);  // left_shoulder z
  ClampStats stats;
  clamp_pose(t, p, stats);
  const Eigen::Vector3d collar =
      rotation_to_euler_xyz(body::rodrigues(Eigen::Vector3d(p[39], p[40], p[41])));
  const Eigen::Vector3d shoulder =
      rotation_to_euler_xyz(body::rodrigues(Eigen::Vector3d(p[48], p[49], p[50])));
  EXPECT_NEAR(collar[2], 15 * kDegree, 1e-6);
  EXPECT_NEAR(shoulder[2], 15 * kDegree, 1e-6);
  EXPECT_EQ(stats.components_changed, 2);
}

}  // namespace
}  // namespace smplsynth::ranges
