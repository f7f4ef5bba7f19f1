#include "animal_plan.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace smplsynth::body::synth {
namespace {

using Vec = Eigen::Vector3d;

constexpr int kLateral = 1;  // y: the animal's left is +y

// SMAL's joints (family.hpp): the spine from the root forward, each leg from its top down.
constexpr int kRoot = 0, kSpine3 = 6, kNeck = 15, kHead = 16, kTail1 = 25, kTail7 = 31, kMouth = 32;
constexpr int kTailJoints = kTail7 - kTail1 + 1;
// Each left leg's four joints (top, middle, lower, paw) and its right twin's first joint.
constexpr std::array<int, 2> kLeftLegs = {7, 17};    // LLeg1, LLegBack1
constexpr std::array<int, 2> kRightLegs = {11, 21};  // RLeg1, RLegBack1

Vec mirrored(Vec v) {
  v[kLateral] = -v[kLateral];
  return v;
}

// v turned by `angle` radians about the lateral axis, forward (+x) towards up (+z).
Vec raised(const Vec& v, double angle) {
  return Eigen::AngleAxisd(-angle, Vec::UnitY()) * v;
}

}  // namespace

const std::array<AnimalShape, kAnimalFamilies>& animal_family_means() {
  // size, legs, body length, girth, width, leg thickness, neck length, neck thickness, neck raise,
  // head, snout, tail length, tail thickness, front/hind, chest depth, paws
  static const std::array<AnimalShape, kAnimalFamilies> means = {{
      {-2.5, -0.5, 0.5, -1.0, -0.5, -1.5, -1.0, -1.0, 0.0, 1.0, -2.0, 2.0, 0.0, -0.5, -0.5, 0.0},
      {-1.0, 0.0, 0.0, -0.5, -0.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 0.0, 1.0, 0.0},
      {2.0, 2.5, 0.5, 0.0, -0.5, -0.5, 2.5, 1.0, 2.0, 0.5, 2.5, -1.0, 0.0, 0.5, 1.0, -1.0},
      {2.0, 0.0, 1.0, 2.0, 1.0, 0.5, 0.0, 1.5, -0.5, 0.5, 0.5, 1.0, -1.0, 0.0, 1.5, -0.5},
      {1.5, -3.0, 0.5, 3.5, 3.0, 2.0, -2.0, 2.5, -1.0, 2.0, 1.0, -3.0, 0.0, 0.0, 0.0, 0.5},
  }};
  return means;
}

BodyPlan build_animal_plan(const AnimalShape& s) {
  // 1. What each parameter scales, per unit (≈ one standard deviation across the families).
  const double size = 1 + 0.12 * s[kAnimalSize];
  const double front_legs = (1 + 0.10 * s[kLegLength]) * (1 + 0.04 * s[kFrontHindRatio]);
  const double hind_legs = (1 + 0.10 * s[kLegLength]) * (1 - 0.04 * s[kFrontHindRatio]);
  const double length = 1 + 0.07 * s[kBodyLength];
  const double girth = 1 + 0.09 * s[kGirth];
  const double width = 1 + 0.08 * s[kBodyWidth];
  const double legs_thick = 1 + 0.10 * s[kLegThickness];
  const double neck = 1 + 0.12 * s[kAnimalNeckLength];
  const double neck_thick = 1 + 0.10 * s[kNeckThickness];
  const double neck_raise = 0.12 * s[kNeckRaise];  // radians
  const double head = 1 + 0.08 * s[kAnimalHeadSize];
  const double snout = 1 + 0.15 * s[kSnoutLength];
  const double tail = 1 + 0.15 * s[kTailLength];
  const double tail_thick = 1 + 0.12 * s[kTailThickness];
  const double chest = 1 + 0.07 * s[kChestDepth];
  const double paw = 1 + 0.10 * s[kPawSize];
  // The legs stand apart as the trunk broadens, so a broad body does not swallow them.
  const double stance = 1 + 0.5 * (width - 1) + 0.3 * (girth - 1);

  // 2. The skeleton, outward from the root (over the hind legs), so a change carries everything
  //    beyond it. Metres; x forward, y left, z up.
  BodyPlan plan;
  plan.lateral_axis = kLateral;
  // SMAL's 3889 vertices spread over the animal's skin give edges about 1.4× the body's, so about
  // half the body's rounds reach as far.
  plan.weight_diffusion_rounds = 12;
  auto& j = plan.joints;
  j.resize(33);
  j[kRoot] = Vec(0, 0, 0);
  constexpr std::array<double, 6> kSpineRise = {0.010, 0.010, 0.005, 0.0, -0.005, 0.0};
  for (int i = 1; i <= kSpine3; ++i)
    j[i] = j[i - 1] + Vec(0.100 * length, 0, kSpineRise[i - 1]);
  // Front legs hang from the last spine joint: shoulder, elbow, wrist, paw.
  j[7] = j[kSpine3] + Vec(0.020, 0.075 * stance, -0.100);
  j[8] = j[7] + front_legs * Vec(-0.040, 0.010, -0.200);
  j[9] = j[8] + front_legs * Vec(0.020, 0.000, -0.220);
  j[10] = j[9] + front_legs * Vec(0.020, 0.000, -0.120);
  // Hind legs hang from the root: hip, stifle, hock, paw.
  j[17] = j[kRoot] + Vec(-0.020, 0.085 * stance, -0.060);
  j[18] = j[17] + hind_legs * Vec(0.080, 0.010, -0.220);
  j[19] = j[18] + hind_legs * Vec(-0.100, 0.000, -0.220);
  j[20] = j[19] + hind_legs * Vec(0.020, 0.000, -0.120);
  j[kNeck] = j[kSpine3] + Vec(0.100, 0, 0.060);
  j[kHead] = j[kNeck] + neck * raised(Vec(0.160, 0, 0.200), neck_raise);
  j[kMouth] = j[kHead] + head * Vec(0.030, 0, -0.070);
  // The tail leaves the rump backwards, drooping a little.
  j[kTail1] = j[kRoot] + Vec(-0.165 * length, 0, 0.020);
  const Vec tail_step = tail * Vec(-0.065, 0, -0.015);
  for (int i = kTail1 + 1; i <= kTail7; ++i)
    j[i] = j[i - 1] + tail_step;

  // 3. The skin's primitives, left side first (the right mirrors it).
  const double g = girth;
  auto& p = plan.primitives;
  constexpr double kTrunk = 0.08, kLimb = 0.02, kPaw = 0.015;
  // The trunk: a rump and one ellipsoid per spine bone, blended wide into one smooth barrel
  // that deepens towards the chest.
  p.push_back(ellipsoid(kRoot, j[kRoot] + Vec(-0.020, 0, -0.030),
                        Vec(0.160 * length, 0.125 * width * g, 0.135 * g), kTrunk));
  for (int i = 1; i < kSpine3; ++i) {
    const double depth = 0.135 + 0.006 * i * chest;
    p.push_back(ellipsoid(i, (j[i] + j[i + 1]) / 2 + Vec(0, 0, -0.040 - 0.004 * i),
                          Vec(0.090 * length, 0.120 * width * g, depth * g), kTrunk));
  }
  p.push_back(ellipsoid(kSpine3, j[kSpine3] + Vec(0.060, 0, -0.070),
                        Vec(0.110 * length, 0.120 * width * g, 0.170 * chest * g), kTrunk));
  // The neck from the withers to the head, the head with a muzzle, a lower jaw and two ears.
  p.push_back(capsule(kSpine3, j[kSpine3] + Vec(0.040, 0, -0.040), j[kNeck], 0.110 * g,
                      0.085 * neck_thick, 0.06));
  p.push_back(capsule(kNeck, j[kNeck], j[kHead], 0.075 * neck_thick, 0.055 * neck_thick, 0.06));
  p.push_back(ellipsoid(kHead, j[kHead] + head * Vec(0.030, 0, 0.010),
                        head * Vec(0.085, 0.068, 0.075), 0.04));
  p.push_back(capsule(kHead, j[kHead] + head * Vec(0.050, 0, -0.005),
                      j[kHead] + head * Vec(0.050 + 0.130 * snout, 0, -0.040), 0.050 * head,
                      0.035 * head, 0.04));
  // The lower jaw hangs a little below the muzzle, so its underside is the jaw's own.
  p.push_back(capsule(kMouth, j[kMouth], j[kMouth] + head * Vec(0.120 * snout, 0, 0.010),
                      0.032 * head, 0.022 * head, 0.03));
  const std::size_t first_ear = p.size();
  p.push_back(ellipsoid(kHead, j[kHead] + head * Vec(-0.015, 0.040, 0.070),
                        head * Vec(0.020, 0.026, 0.040), 0.02));
  p.push_back(mirror(p[first_ear], kHead, kLateral));
  // The tail, tapering to its tip one step beyond the last joint.
  for (int i = 0; i < kTailJoints; ++i) {
    const int joint = kTail1 + i;
    const double ra = (0.035 - 0.0030 * i) * tail_thick, rb = (0.032 - 0.0030 * i) * tail_thick;
    p.push_back(capsule(joint, j[joint], j[joint] + tail_step, ra, rb, i == 0 ? 0.05 : kLimb));
  }
  // Legs: the upper bone is thick and blends into the trunk; thicker legs grow outward (the
  // shield faces the midline).
  const auto add_leg = [&](int top, double upper_radius) {
    const double l = legs_thick;
    p.push_back(
        capsule(top, j[top] + Vec(0, 0, 0.040), j[top + 1], upper_radius * l, 0.048 * l, 0.05));
    p.back().shield = Vec(0, -1, 0);
    p.push_back(capsule(top + 1, j[top + 1], j[top + 2], 0.042 * l, 0.030 * l, kLimb));
    p.push_back(capsule(top + 2, j[top + 2], j[top + 3], 0.030 * l, 0.027 * l, kPaw));
    p.push_back(ellipsoid(top + 3, j[top + 3] + Vec(0.025, 0, -0.025) * paw,
                          Vec(0.045, 0.034, 0.026) * paw * l, kPaw));
  };
  const std::size_t first_left = p.size();
  add_leg(kLeftLegs[0], 0.065);
  add_leg(kLeftLegs[1], 0.068);
  const std::size_t last_left = p.size();
  for (int leg = 0; leg < 2; ++leg)
    for (int k = 0; k < 4; ++k)
      j[kRightLegs[leg] + k] = mirrored(j[kLeftLegs[leg] + k]);
  for (std::size_t i = first_left; i < last_left; ++i) {
    const int left = p[i].joint;
    const int leg = left >= kLeftLegs[1] ? 1 : 0;
    p.push_back(mirror(p[i], kRightLegs[leg] + (left - kLeftLegs[leg]), kLateral));
  }

  // 4. Size scales the whole animal about the root.
  scale_plan(plan, size);
  return plan;
}

}  // namespace smplsynth::body::synth
