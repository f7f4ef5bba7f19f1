#include "smplsynth/ranges/anatomy.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "smplsynth/body/model.hpp"

namespace smplsynth::ranges {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr int kX = 0, kY = 1, kZ = 2;

// SMPL joint indices (docs/design.md §4).
constexpr int kLeftHip = 1, kRightHip = 2, kSpine1 = 3, kLeftKnee = 4, kRightKnee = 5, kSpine2 = 6,
              kSpine3 = 9, kLeftShoulder = 16, kRightShoulder = 17, kLeftElbow = 18,
              kRightElbow = 19;

AnatomicalLimit limit(int joint, int axis, double lo_degrees, double hi_degrees,
                      std::string_view source) {
  return {{joint, axis}, {lo_degrees * kDegree, hi_degrees * kDegree}, source};
}

// Rajagopal2015.osim coordinate ranges (degrees = the file's radians × 180/π, exact to 0.01°):
//   hip_flexion [-30, 120]  hip_adduction [-50, 30]  hip_rotation [-40, 40]
//   knee_angle [0, 120]
//   lumbar_extension, lumbar_bending, lumbar_rotation [-90, 90] each
//   arm_flex [-90, 90]  arm_add [-120, 90]  arm_rot [-90, 90]
//   elbow_flex [0, 150]
// Mapping to SMPL (x = body's left, y = up, z = forward; right-hand rule):
//   * Hips. Flexion swings the thigh forward, which is a negative rotation about SMPL x on both
//     sides (Table 5's hip x (−90, 0) is flexion): x = −flexion → [−120, 30]. Adduction (thigh
//     towards the midline) is +z on the right leg and −z on the left: right z = adduction
//     → [−50, 30], left z = −adduction → [−30, 50]. Internal rotation is about y: ±40.
//   * Knees. Flexion swings the shank backward: +x on both sides → x ∈ [0, 120] (Table 5: (0,
//   100)).
//     The model's knee is a one-degree-of-freedom joint, so y and z get no limit here.
//   * Spine. SMPL splits the lumbar/thoracic spine into spine1..3; each is held to the single
//     lumbar joint's ±90 (extension ↔ x, rotation ↔ y, bending ↔ z): generous, never too strict.
//   * Shoulders. OpenSim measures arm angles from the arm hanging down; SMPL's rest pose has the
//     arm abducted 90° (T-pose). Adduction from the T-pose lowers the arm: −z on the left arm
//     (which points along +x), +z on the right; [−120, 90] from hanging is [−30, 180] from the
//     T-pose: left z ∈ [−180, 30], right z ∈ [−30, 180]. With the arm horizontal, flexion swings
//     it forward about the vertical axis (y, ±90) and axial rotation is about the arm (x, ±90).
//   * Elbows. Flexion brings the forearm forward about y: −y on the left arm, +y on the right
//     (Table 5: (−60, 0) and (0, 60)) → left y ∈ [−150, 0], right y ∈ [0, 150].
const std::array<AnatomicalLimit, 25> kLimits = {
    limit(kLeftHip, kX, -120, 30, "hip_flexion_l [-30, 120], negated"),
    limit(kLeftHip, kY, -40, 40, "hip_rotation_l [-40, 40]"),
    limit(kLeftHip, kZ, -30, 50, "hip_adduction_l [-50, 30], negated"),
    limit(kRightHip, kX, -120, 30, "hip_flexion_r [-30, 120], negated"),
    limit(kRightHip, kY, -40, 40, "hip_rotation_r [-40, 40]"),
    limit(kRightHip, kZ, -50, 30, "hip_adduction_r [-50, 30]"),
    limit(kLeftKnee, kX, 0, 120, "knee_angle_l [0, 120]"),
    limit(kRightKnee, kX, 0, 120, "knee_angle_r [0, 120]"),
    limit(kSpine1, kX, -90, 90, "lumbar_extension [-90, 90]"),
    limit(kSpine1, kY, -90, 90, "lumbar_rotation [-90, 90]"),
    limit(kSpine1, kZ, -90, 90, "lumbar_bending [-90, 90]"),
    limit(kSpine2, kX, -90, 90, "lumbar_extension [-90, 90]"),
    limit(kSpine2, kY, -90, 90, "lumbar_rotation [-90, 90]"),
    limit(kSpine2, kZ, -90, 90, "lumbar_bending [-90, 90]"),
    limit(kSpine3, kX, -90, 90, "lumbar_extension [-90, 90]"),
    limit(kSpine3, kY, -90, 90, "lumbar_rotation [-90, 90]"),
    limit(kSpine3, kZ, -90, 90, "lumbar_bending [-90, 90]"),
    limit(kLeftShoulder, kX, -90, 90, "arm_rot_l [-90, 90]"),
    limit(kLeftShoulder, kY, -90, 90, "arm_flex_l [-90, 90]"),
    limit(kLeftShoulder, kZ, -180, 30, "arm_add_l [-120, 90] from the T-pose, negated"),
    limit(kRightShoulder, kX, -90, 90, "arm_rot_r [-90, 90]"),
    limit(kRightShoulder, kY, -90, 90, "arm_flex_r [-90, 90]"),
    limit(kRightShoulder, kZ, -30, 180, "arm_add_r [-120, 90] from the T-pose"),
    limit(kLeftElbow, kY, -150, 0, "elbow_flex_l [0, 150], negated"),
    limit(kRightElbow, kY, 0, 150, "elbow_flex_r [0, 150]"),
};

std::string degrees(Bound bound) {
  std::ostringstream out;
  out << "[" << bound.lo / kDegree << ", " << bound.hi / kDegree << "]°";
  return out.str();
}

// Rounding slack: a bound typed in degrees and converted must not trip a limit it equals.
constexpr double kSlack = 1e-9;

}  // namespace

std::span<const AnatomicalLimit> anatomical_limits() {
  return kLimits;
}

std::optional<AnatomicalLimit> anatomical_limit(Component component) {
  for (const AnatomicalLimit& l : anatomical_limits())
    if (l.component == component) return l;
  return std::nullopt;
}

std::vector<AnatomyViolation> check_anatomy(const RangeTable& table) {
  static const char kAxes[] = "xyz";
  std::vector<AnatomyViolation> violations;
  for (const AnatomicalLimit& l : anatomical_limits()) {
    // The limits are SMPL's joints (their indices there); the table may index other joints.
    const int j = table.joint_index(body::smpl_joint_names()[l.component.joint]);
    if (j < 0) continue;
    const Bound b = table.bounds[j][l.component.axis];
    if (b.lo >= l.range.lo - kSlack && b.hi <= l.range.hi + kSlack) continue;
    std::ostringstream message;
    message << body::smpl_joint_names()[l.component.joint] << "." << kAxes[l.component.axis] << ": "
            << degrees(b) << " leaves the anatomical range " << degrees(l.range)
            << " (Rajagopal et al. 2016, " << l.source << ")";
    violations.push_back({l.component, b, l, message.str()});
  }
  return violations;
}

}  // namespace smplsynth::ranges
