// Projecting given poses (motion capture, other datasets) into a pose-range table.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "smplsynth/ranges/table.hpp"

namespace smplsynth::ranges {

struct ClampStats {
  std::int64_t poses = 0;               // poses seen
  std::int64_t poses_changed = 0;       // poses with at least one component moved
  std::int64_t components_changed = 0;  // components moved, over all poses
  double max_change = 0.0;              // radians, the largest single move
  double mean_change = 0.0;             // radians, over the moved components
};

// The float32 values a bound admits: [lo, hi] with lo the smallest float ≥ bound.lo and hi the
// largest float ≤ bound.hi. When no float lies in the bound (fixed values, or bounds narrower
// than a float's spacing) both are the float nearest the bound's midpoint. The sampler draws
// inside this interval and clamping projects onto it, so "within the bound" is exact in float.
struct FloatInterval {
  float lo = 0.0f;
  float hi = 0.0f;
};
FloatInterval float_interval(const Bound& bound);

// Euler-xyz tables: a joint counts as inside its box when each of its Euler angles is within
// this much (radians, ≈ 0.0006°) of its bound. Converting a float32 axis-angle vector to Euler
// angles loses ~1e-7 rad, so a tighter test would move poses that sit on a bound and would not
// be idempotent.
inline constexpr double kEulerTolerance = 1e-5;

// Clamps one pose (3J axis-angle radians, in place; J = table.joint_count()) into `table`:
//  * axis-angle tables: per component, onto float_interval(bound) (fixed and unlisted components
//    become their value); tied components all take the clamped mean of their values;
//  * euler-xyz tables: each joint whose rotation is not inside its box (see kEulerTolerance) is
//    converted to the XYZ Euler angles (of the two equivalent triples, and their 2π shifts, the one
//    nearest the box), clamped per angle, ties set to their clamped mean, and converted back.
//    Joints already inside keep their values bit for bit.
// Idempotent, and the identity on poses already inside the table. Values must be finite (NaN
// stays NaN; the CLI rejects non-finite input). Accumulates into `stats`
// (changes measured per axis-angle component).
void clamp_pose(const RangeTable& table, std::span<float> pose, ClampStats& stats);

// Intrinsic XYZ Euler angles (a, b, c) of a rotation, R = Rx(a)·Ry(b)·Rz(c), with b ∈ [−π/2, π/2]
// and a, c ∈ (−π, π]. At gimbal lock (|cos b| < 1e-9) only a ± c is determined; c = 0 there.
Eigen::Vector3d rotation_to_euler_xyz(const Eigen::Matrix3d& rotation);

// R = Rx(a)·Ry(b)·Rz(c) for euler = (a, b, c), radians.
Eigen::Matrix3d euler_xyz_to_rotation(const Eigen::Vector3d& euler);

}  // namespace smplsynth::ranges
