// The default body's blueprint: a 24-joint SMPL skeleton and the smooth primitives (tapered
// capsules and ellipsoids) whose blended signed distance is the skin, as functions of ten shape
// parameters. The same plan gives the surface (at parameters 0), the skinning weights (which
// primitive a skin point belongs to) and the shape space (how each primitive moves when one
// parameter changes).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace smplsynth::body::synth {

inline constexpr int kShapeParameters = 10;

// One unit of each parameter is about one standard deviation of an adult population
// (docs/default-body.md lists what each does and by how much).
enum ShapeParameter {
  kStature,
  kBodyMass,
  kTorsoLegRatio,
  kShoulderWidth,
  kHipWidth,
  kArmLength,
  kHeadSize,
  kChestBelly,
  kLimbThickness,
  kNeckLength,
};

using ShapeVector = std::array<double, kShapeParameters>;

// A tapered capsule from a (radius ra) to b (radius rb), or an axis-aligned ellipsoid at centre
// `a` with semi-axes `radii`. Every primitive belongs to one joint (its skinning bone).
struct Primitive {
  enum class Kind { kCapsule, kEllipsoid } kind;
  int joint;
  Eigen::Vector3d a;                                // capsule start or ellipsoid centre, metres
  Eigen::Vector3d b;                                // capsule end (unused for ellipsoids)
  double ra = 0, rb = 0;                            // capsule radii, metres
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();  // ellipsoid semi-axes, metres
  double blend = 0.02;  // smooth-union radius with the primitives before it, metres
  // Capsules: a unit direction in which a change of radius is mostly withheld (the inner thigh,
  // so that heavier legs grow outward rather than into each other); zero for none.
  Eigen::Vector3d shield = Eigen::Vector3d::Zero();

  // Approximate signed distance (metres, negative inside): exact for capsules of equal radii and
  // for spheres, a smooth bound otherwise.
  double distance(const Eigen::Vector3d& x) const;
  // Where the point x of this primitive goes when the primitive becomes `moved`: its position
  // along the axis and its radial offset are kept in proportion (capsules), or its coordinates
  // are scaled per axis (ellipsoids).
  Eigen::Vector3d map_to(const Primitive& moved, const Eigen::Vector3d& x) const;
};

struct BodyPlan {
  std::array<Eigen::Vector3d, 24> joints;  // rest joints, metres (SMPL order, docs/design.md §4)
  std::vector<Primitive> primitives;       // the same list, in the same order, for every shape
};

// The blueprint at the given shape parameters.
BodyPlan build_plan(const ShapeVector& shape);

// Smooth union of the primitives' distances, in order, each with its own blend radius (metres,
// negative inside): the skin is its zero set.
double body_distance(const BodyPlan& plan, const Eigen::Vector3d& x);

// Each primitive's share of the skin point x: a softmax of −(distance − nearest) / width, so that
// a point is owned by the primitive it lies on and shared smoothly where primitives blend.
// out: one weight per primitive, summing to 1.
void primitive_shares(const BodyPlan& plan, const Eigen::Vector3d& x, double width,
                      std::vector<double>& out);

// Blending widths, metres.
inline constexpr double kSkinShareWidth =
    0.020;  // skinning weights: rigid mid-bone, soft at joints
inline constexpr double kShapeShareWidth = 0.030;  // shape displacements: broad, so no folds

}  // namespace smplsynth::body::synth
