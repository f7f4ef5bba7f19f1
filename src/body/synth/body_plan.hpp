// A blueprint of a procedural body: a skeleton and the smooth primitives (tapered capsules and
// ellipsoids) whose blended signed distance is the skin, as functions of shape parameters. The
// same plan gives the surface (at parameters 0), the skinning weights (which primitive a skin
// point belongs to) and the shape space (how each primitive moves when one parameter changes).
// This file holds the pieces every blueprint shares and the default body's 24-joint SMPL plan;
// animal_plan.hpp holds the default animal's.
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
  std::vector<Eigen::Vector3d> joints;  // J rest joints, metres, in the model's joint order
  std::vector<Primitive> primitives;    // the same list, in the same order, for every shape
  // The axis across the body (0 = x for the body, 1 = y for the animal): joints off its zero
  // plane belong to a left or right limb.
  int lateral_axis = 0;
  // Rounds of diffusing the skinning weights over the skin where its edges are of mean length
  // (skinning_weights): the reach is about √rounds edges, so a coarser mesh wants fewer.
  int weight_diffusion_rounds = 24;
};

// The default body's blueprint at the given shape parameters (24 joints in SMPL's order,
// docs/design.md §4).
BodyPlan build_plan(const ShapeVector& shape);

// Primitive constructors for the blueprints (metres).
Primitive capsule(int joint, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra,
                  double rb, double blend);
Primitive ellipsoid(int joint, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii,
                    double blend);
// `p` reflected across the plane where coordinate `axis` is 0, owned by `joint`.
Primitive mirror(const Primitive& p, int joint, int axis);
// Every joint and primitive scaled by `factor` about the origin (a taller or larger body).
void scale_plan(BodyPlan& plan, double factor);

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
