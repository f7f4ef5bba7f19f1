// Drawing betas and poses from a pose-range table, deterministically.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "smplsynth/core/matrix.hpp"
#include "smplsynth/ranges/table.hpp"

namespace smplsynth::ranges {

// Draw k of a stream is a pure function of (table, seed, stream, k): it does not depend on the
// thread count, on other draws, or on the order they are made in (docs/design.md §3). `stream`
// separates independent uses of one seed (e.g. the poses of two dataset splits).
//
// The generator. Pose k of (seed, stream) reads the counter-based RandomStream (core/random.hpp,
// SplitMix64 over a Weyl sequence) keyed by (seed, "ranges.pose.<stream>", k), stream written in
// decimal; betas use (seed, "ranges.betas.<stream>", k).
//  * Pose: the stream's first 3J u64 draws are slots, one per component in joint-major order
//    (slot 3j + a is joint j, axis a), whether the component uses it or not, so that changing one
//    joint's bound leaves every other joint's values unchanged. A free component takes
//    u = (slot >> 11)·2⁻⁵³ ∈ [0, 1) (exact) and x = lo + (hi − lo)·u in double (IEEE-rounded; the
//    file is compiled with -ffp-contract=off so no FMA changes the rounding), rounded to float and
//    kept inside float_interval(bound) (clamp.hpp). A tie draws once, from the slot of its first
//    member in joint-major order, and gives every member that value. Fixed and unlisted
//    components are float_interval(bound).lo exactly (0 for unlisted joints).
//    Axis-angle tables: these are the pose, bit for bit the same on every IEEE-754 platform.
//    Euler-xyz tables: the values are each joint's intrinsic XYZ angles (a, b, c) (degrees in
//    the file, radians here), R = Rx(a)·Ry(b)·Rz(c), converted to axis-angle through a unit
//    quaternion (euler_xyz_to_axis_angle). This uses sin, cos and atan2 from the C library, so
//    it is bit-reproducible on one platform and within ~1 ulp across platforms.
//  * Betas: value i of identity k, in order i = 0..B−1, so the first B' of B values do not depend
//    on B. Uniform: one u64 draw each, x = lo + (hi − lo)·u as above (exact arithmetic). Normal:
//    Marsaglia's polar method on pairs of draws mapped to (−1, 1), with a logarithm computed here
//    from IEEE basic operations only (no libm), so it too is platform-independent; x = mean +
//    stddev·z. Then the optional clamp to [clamp.lo, clamp.hi].
class Sampler {
 public:
  // `table` indexed by the joints of the poses to draw: resolve_table's, for a model.
  explicit Sampler(RangeTable table);
  const RangeTable& table() const { return table_; }

  // pose: 3J values (J = table().joint_count(); SMPL: 72), axis-angle radians, joint-major (the
  // forward pass's layout):
  // uniform within each component's bound, ties honoured, fixed and unlisted components exact;
  // for euler-xyz tables the Euler angles are drawn and converted to axis-angle.
  void pose(std::uint64_t seed, std::uint64_t stream, std::uint64_t k,
            std::span<float> pose) const;
  // betas: table().betas.count values (K) from the table's distribution (clamped when it says so).
  // Throws Error when betas.size() != K.
  void betas(std::uint64_t seed, std::uint64_t stream, std::uint64_t k,
             std::span<float> betas) const;

 private:
  RangeTable table_;
  // Per joint-major component, the tie it belongs to (index into table_.ties) or −1, and for each
  // tie the slot of its first member.
  std::vector<int> tie_of_;  // 3J
  std::vector<int> tie_slot_;
};

// Draws 0..B−1 of (seed, stream), in parallel (each draw depends only on its counter):
//   betas  B×K, K = the table's betas.count
//   pose   B×3J, axis-angle radians
struct SampledBodies {
  RowMatrixXf betas;
  RowMatrixXf pose;
};
SampledBodies sample_bodies(const Sampler& sampler, std::uint64_t seed, std::uint64_t stream,
                            std::int64_t B);

// Intrinsic XYZ Euler angles (a, b, c), radians, to the axis-angle vector ω (|ω| ≤ π) of
// R = Rx(a)·Ry(b)·Rz(c). Robust near 0 and π (via Shepperd's quaternion; ω = 2·atan2(|v|, w)·v/|v|,
// with w ≥ 0, and its series when |v| is tiny).
Eigen::Vector3d euler_xyz_to_axis_angle(const Eigen::Vector3d& euler);
// The axis-angle vector (radians) of a rotation matrix, |ω| ≤ π; robust as above.
Eigen::Vector3d rotation_to_axis_angle(const Eigen::Matrix3d& rotation);

}  // namespace smplsynth::ranges
