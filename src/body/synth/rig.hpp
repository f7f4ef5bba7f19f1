// A procedural body's rig, computed from its blueprint: skinning weights, joint regressor and
// shape space for a given skin mesh. J = plan.joints.size().
#pragma once

#include <span>
#include <vector>

#include "body_plan.hpp"
#include "isosurface.hpp"
#include "smplsynth/body/model.hpp"

namespace smplsynth::body::synth {

inline constexpr int kMaxWeightsPerVertex = 4;

// V×J weights: each vertex's primitive shares (kSkinShareWidth) summed per joint, diffused over
// the mesh for a few rounds, the largest four kept and renormalised.
SparseRowMatrixXf skinning_weights(const BodyPlan& plan, const TriangleMesh& skin);

// J×V: row j is a convex combination of skin vertices around joint j that reproduces
// plan.joints[j]. Rays cast from the joint in 96 directions hit the skin at points that are
// themselves convex combinations of a triangle's vertices; of the tetrahedra on the nearest hits
// that contain the joint, the eight most compact are averaged (barycentric weights), so the
// joint sits well inside the vertices that carry it.
SparseRowMatrixXf joint_regressor(const BodyPlan& plan, const TriangleMesh& skin);

// 3V×K, K = moved.size(): column k is where each vertex goes when the blueprint becomes
// moved[k] (shape parameter k at one unit), minus where it is: each primitive maps the vertex to
// its moved self (Primitive::map_to) and the results are blended with broad shares
// (kShapeShareWidth), so the field is smooth.
RowMatrixXf shape_directions(const BodyPlan& rest, std::span<const BodyPlan> moved,
                             const TriangleMesh& skin);

}  // namespace smplsynth::body::synth
