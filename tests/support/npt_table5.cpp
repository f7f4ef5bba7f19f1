#include "support/npt_table5.hpp"

#include <array>
#include <numbers>

namespace smplsynth::testing {
namespace {

struct Range {
  double lo, hi;  // degrees
};
constexpr Range sym(double a) {
  return {-a, a};
}
constexpr Range kZero{0, 0};

// x / y / z per SMPL joint.
constexpr std::array<std::array<Range, 3>, 24> kTable5 = {{
    {sym(2), sym(2), sym(2)},               // pelvis
    {Range{-90, 0}, kZero, Range{0, 40}},   // left_hip
    {Range{-90, 0}, kZero, Range{-40, 0}},  // right_hip
    {sym(1), sym(1), sym(1)},               // spine1
    {Range{0, 100}, kZero, kZero},          // left_knee
    {Range{0, 100}, kZero, kZero},          // right_knee
    {sym(1), sym(1), sym(1)},               // spine2
    {sym(10), sym(10), sym(1)},             // left_ankle
    {sym(10), sym(10), sym(1)},             // right_ankle
    {sym(1), sym(1), sym(1)},               // spine3
    {sym(1), sym(1), sym(1)},               // left_foot
    {sym(1), sym(1), sym(1)},               // right_foot
    {sym(3), sym(3), sym(3)},               // neck
    {kZero, sym(30), sym(30)},              // left_collar
    {kZero, sym(30), sym(30)},              // right_collar
    {sym(3), sym(3), sym(3)},               // head
    {kZero, sym(30), sym(30)},              // left_shoulder
    {kZero, sym(30), sym(30)},              // right_shoulder
    {kZero, Range{-60, 0}, kZero},          // left_elbow
    {kZero, Range{0, 60}, kZero},           // right_elbow
    {sym(10), sym(10), sym(10)},            // left_wrist
    {sym(10), sym(10), sym(10)},            // right_wrist
    {sym(5), Range{0, 10}, Range{-10, 0}},  // left_hand
    {sym(5), Range{-10, 0}, Range{0, 10}},  // right_hand
}};

// The σ of each SMAL joint's rotation, radians, by group (modest_animal_pose()).
double animal_joint_sigma(int joint) {
  if (joint == 0) return 0.0;                                   // root
  if (joint <= 6) return 0.08;                                  // spine
  if (joint <= 14 || (joint >= 17 && joint <= 24)) return 0.2;  // legs
  if (joint <= 16) return 0.15;                                 // neck, head
  if (joint <= 31) return 0.25;                                 // tail
  return 0.1;                                                   // jaw
}

}  // namespace

Eigen::VectorXf table5_pose(RandomStream& random) {
  Eigen::VectorXf pose(72);
  for (int j = 0; j < 24; ++j)
    for (int a = 0; a < 3; ++a)
      pose[3 * j + a] = static_cast<float>(random.uniform(kTable5[j][a].lo, kTable5[j][a].hi) *
                                           std::numbers::pi / 180.0);
  return pose;
}

Eigen::VectorXf modest_animal_pose(RandomStream& random) {
  Eigen::VectorXf pose(99);
  for (int j = 0; j < 33; ++j)
    for (int a = 0; a < 3; ++a)
      pose[3 * j + a] = static_cast<float>(animal_joint_sigma(j) * random.normal());
  return pose;
}

}  // namespace smplsynth::testing
