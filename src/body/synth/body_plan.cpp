#include "body_plan.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace smplsynth::body::synth {
namespace {

using Vec = Eigen::Vector3d;

// Right-side joints mirror left-side ones (SMPL numbering): left → right.
constexpr std::array<std::pair<int, int>, 10> kMirror = {
    {{1, 2}, {4, 5}, {7, 8}, {10, 11}, {13, 14}, {16, 17}, {18, 19}, {20, 21}, {22, 23}}};

constexpr double kShieldStrength = 0.9;

Vec mirrored(Vec v, int axis) {
  v[axis] = -v[axis];
  return v;
}

double smooth_min(double a, double b, double k) {
  // Polynomial smooth minimum (Quílez): equals min(a, b) where |a − b| ≥ k.
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

}  // namespace

Primitive capsule(int joint, const Vec& a, const Vec& b, double ra, double rb, double blend) {
  return {.kind = Primitive::Kind::kCapsule,
          .joint = joint,
          .a = a,
          .b = b,
          .ra = ra,
          .rb = rb,
          .blend = blend};
}

Primitive ellipsoid(int joint, const Vec& centre, const Vec& radii, double blend) {
  return {.kind = Primitive::Kind::kEllipsoid,
          .joint = joint,
          .a = centre,
          .b = centre,
          .radii = radii,
          .blend = blend};
}

Primitive mirror(const Primitive& p, int joint, int axis) {
  Primitive q = p;
  q.joint = joint;
  q.a = mirrored(p.a, axis);
  q.b = mirrored(p.b, axis);
  q.shield = mirrored(p.shield, axis);
  return q;
}

void scale_plan(BodyPlan& plan, double factor) {
  for (Vec& joint : plan.joints)
    joint *= factor;
  for (Primitive& primitive : plan.primitives) {
    primitive.a *= factor;
    primitive.b *= factor;
    primitive.ra *= factor;
    primitive.rb *= factor;
    primitive.radii *= factor;
  }
}

double Primitive::distance(const Vec& x) const {
  if (kind == Kind::kEllipsoid) {
    // The bound k0 (k0 − 1) / k1 of Quílez's ellipsoid distance: exact for spheres, smooth.
    const Vec p = x - a;
    const double k0 = p.cwiseQuotient(radii).norm();
    const double k1 = p.cwiseQuotient(radii.cwiseProduct(radii)).norm();
    return k1 == 0.0 ? -radii.minCoeff() : k0 * (k0 - 1.0) / k1;
  }
  const Vec axis = b - a;
  const double t = std::clamp((x - a).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * axis)).norm() - (ra + t * (rb - ra));
}

Vec Primitive::map_to(const Primitive& moved, const Vec& x) const {
  if (kind == Kind::kEllipsoid)
    return moved.a + moved.radii.cwiseQuotient(radii).cwiseProduct(x - a);
  // 1. Position along the axis (unclamped, so caps follow the ends) and radial offset.
  const Vec axis = b - a, moved_axis = moved.b - moved.a;
  const double t = (x - a).dot(axis) / axis.squaredNorm();
  const Vec radial = x - a - t * axis;
  // 2. The radial offset turns with the axis and scales with the radius at that point.
  const double tc = std::clamp(t, 0.0, 1.0);
  double scale = (moved.ra + tc * (moved.rb - moved.ra)) / (ra + tc * (rb - ra));
  if (radial.squaredNorm() > 0) {
    const double facing = std::max(0.0, radial.normalized().dot(shield));
    scale = 1 + (scale - 1) * (1 - kShieldStrength * facing);
  }
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(axis, moved_axis);
  return moved.a + t * moved_axis + scale * (turn * radial);
}

BodyPlan build_plan(const ShapeVector& s) {
  // 1. What each parameter scales, per unit (≈ one standard deviation).
  const double stature = 1 + 0.040 * s[kStature];
  const double torso_girth = 1 + 0.070 * s[kBodyMass];
  const double limb_girth = (1 + 0.050 * s[kBodyMass]) * (1 + 0.070 * s[kLimbThickness]);
  const double legs = 1 + 0.025 * s[kTorsoLegRatio];
  const double torso = 1 - 0.025 * s[kTorsoLegRatio];
  const double shoulders = 1 + 0.050 * s[kShoulderWidth];
  const double hips = 1 + 0.060 * s[kHipWidth];
  const double arms = 1 + 0.035 * s[kArmLength];
  const double head = 1 + 0.050 * s[kHeadSize];
  const double belly = s[kChestBelly];
  const double neck = 1 + 0.080 * s[kNeckLength];
  const auto sx = [](const Vec& v, double fx) { return Vec(v.x() * fx, v.y(), v.z()); };
  const auto sy = [](const Vec& v, double fy) { return Vec(v.x(), v.y() * fy, v.z()); };

  // 2. The skeleton, outward from the pelvis, so a change carries everything beyond it.
  //    Metres; y up, the body faces +z, its left is +x (docs/design.md §3).
  BodyPlan plan;
  auto& j = plan.joints;
  j.resize(24);
  j[0] = Vec(0, 0, 0);
  j[3] = j[0] + sy(Vec(0, 0.105, -0.015), torso);
  j[6] = j[3] + sy(Vec(0, 0.130, 0.010), torso);
  j[9] = j[6] + sy(Vec(0, 0.060, 0.005), torso);
  j[12] = j[9] + sy(Vec(0, 0.210, -0.020), torso);
  j[15] = j[12] + neck * Vec(0, 0.090, 0.030);
  j[13] = j[9] + sy(sx(Vec(0.075, 0.125, -0.010), shoulders), torso);
  j[16] = j[13] + sx(Vec(0.095, 0.030, -0.010), shoulders);
  j[18] = j[16] + arms * Vec(0.260, 0.000, -0.010);
  j[20] = j[18] + arms * Vec(0.250, 0.000, 0.000);
  j[22] = j[20] + arms * Vec(0.085, -0.002, 0.000);
  j[1] = j[0] + sx(Vec(0.090, -0.075, -0.005), hips);
  j[4] = j[1] + legs * Vec(0.018, -0.415, 0.010);
  j[7] = j[4] + legs * Vec(0.007, -0.385, -0.040);
  j[10] = j[7] + Vec(0.010, -0.060, 0.115);

  // 3. The skin's primitives, left side first (the right mirrors it).
  const double g = torso_girth, l = limb_girth;
  auto& p = plan.primitives;
  // Torso: overlapping ellipsoids blended wide, so the trunk is one smooth shape.
  constexpr double kTrunk = 0.07, kLimb = 0.02, kHand = 0.015;
  p.push_back(ellipsoid(0, j[0] + Vec(0, -0.035, -0.010),
                        Vec(0.155 * (1 + 0.035 * s[kHipWidth]), 0.105, 0.100) * g, kTrunk));
  // The crotch belongs to the pelvis, so the two thighs never share an edge.
  p.push_back(ellipsoid(0, j[0] + sx(Vec(0, -0.130, -0.012), hips),
                        Vec(0.05 * hips, 0.045, 0.06) * g, 0.04));
  p.push_back(ellipsoid(3, j[3] + Vec(0, -0.005, 0.010 + 0.010 * belly),
                        Vec(0.128, 0.105, 0.088 * (1 + 0.060 * belly)) * g, kTrunk));
  p.push_back(ellipsoid(6, j[6] + Vec(0, -0.010, 0.010 + 0.008 * belly),
                        Vec(0.135, 0.105, 0.092 * (1 + 0.045 * belly)) * g, kTrunk));
  p.push_back(ellipsoid(
      9, j[9] + Vec(0, 0.055, 0.005 + 0.004 * belly),
      Vec(0.160 * (1 + 0.015 * s[kShoulderWidth]), 0.125, 0.102 * (1 + 0.035 * belly)) * g,
      kTrunk));
  p.push_back(capsule(12, j[12] + Vec(0, -0.050, 0), j[15] + Vec(0, -0.005, -0.010),
                      0.056 * (1 + 0.02 * s[kBodyMass]), 0.050 * (1 + 0.02 * s[kBodyMass]), 0.04));
  p.push_back(
      ellipsoid(15, j[15] + head * Vec(0, 0.060, 0.015), head * Vec(0.078, 0.100, 0.095), 0.03));
  const std::size_t first_left = p.size();
  p.push_back(capsule(13, j[13] + Vec(-0.045, 0.020, -0.010), j[16] + Vec(0, 0.005, 0), 0.058 * l,
                      0.054 * l, 0.05));
  p.push_back(capsule(16, j[16], j[18], 0.052 * l, 0.040 * l, kLimb));
  p.push_back(capsule(18, j[18], j[20], 0.040 * l, 0.029 * l, kLimb));
  p.push_back(ellipsoid(20, j[20] + arms * Vec(0.055, -0.002, 0), Vec(0.052, 0.020, 0.043), kHand));
  p.push_back(ellipsoid(22, j[22] + arms * Vec(0.035, -0.003, 0), Vec(0.050, 0.015, 0.038), kHand));
  p.push_back(capsule(1, j[1] + Vec(0, 0.010, 0), j[4], 0.076 * l, 0.052 * l, 0.03));
  p.back().shield = Vec(-1, 0, 0);
  p.push_back(capsule(4, j[4], j[7], 0.051 * l, 0.034 * l, kLimb));
  p.push_back(ellipsoid(7, j[7] + Vec(0, -0.040, 0.045), Vec(0.045, 0.040, 0.095), kHand));
  p.push_back(ellipsoid(10, j[10] + Vec(0, 0.000, 0.035), Vec(0.046, 0.022, 0.050), kHand));
  const std::size_t last_left = p.size();
  for (const auto& [left, right] : kMirror)
    j[right] = mirrored(j[left], 0);
  for (std::size_t i = first_left; i < last_left; ++i) {
    const auto pair = std::find_if(kMirror.begin(), kMirror.end(),
                                   [&](const auto& m) { return m.first == p[i].joint; });
    p.push_back(mirror(p[i], pair->second, 0));
  }

  // 4. Stature scales the whole body about the pelvis.
  scale_plan(plan, stature);
  return plan;
}

double body_distance(const BodyPlan& plan, const Vec& x) {
  double d = plan.primitives.front().distance(x);
  for (std::size_t i = 1; i < plan.primitives.size(); ++i)
    d = smooth_min(d, plan.primitives[i].distance(x), plan.primitives[i].blend);
  return d;
}

void primitive_shares(const BodyPlan& plan, const Vec& x, double width, std::vector<double>& out) {
  out.resize(plan.primitives.size());
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = plan.primitives[i].distance(x);
    nearest = std::min(nearest, out[i]);
  }
  double total = 0.0;
  for (double& share : out) {
    share = std::exp(-(share - nearest) / width);
    total += share;
  }
  for (double& share : out)
    share /= total;
}

}  // namespace smplsynth::body::synth
