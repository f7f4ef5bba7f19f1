#include "synthesis.hpp"

#include <algorithm>

#include "remesh.hpp"
#include "rig.hpp"

namespace smplsynth::body::synth {

TriangleMesh synthesize_skin(const BodyPlan& plan, const SkinResolution& resolution) {
  // 1. A fine isosurface over a box holding every primitive, with a margin of a few cells.
  const auto distance = [&plan](const Eigen::Vector3d& x) { return body_distance(plan, x); };
  Eigen::Vector3d low(1e9, 1e9, 1e9), high(-1e9, -1e9, -1e9);
  for (const Primitive& p : plan.primitives) {
    const Eigen::Vector3d reach =
        Eigen::Vector3d::Constant(std::max({p.ra, p.rb, p.radii.maxCoeff()}));
    low = low.cwiseMin(p.a - reach).cwiseMin(p.b - reach);
    high = high.cwiseMax(p.a + reach).cwiseMax(p.b + reach);
  }
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(3 * resolution.grid_step);
  const TriangleMesh fine =
      extract_isosurface(distance, low - margin, high + margin, resolution.grid_step);
  // 2. The exact vertex count, with even triangles, on the same surface.
  return remesh_to_vertex_count(fine, resolution.vertices, distance, resolution.relax_steps);
}

ModelArrays rigged_arrays(const BodyPlan& rest, std::span<const BodyPlan> moved,
                          const TriangleMesh& skin, std::span<const int> parents,
                          std::span<const std::string> names) {
  const int V = static_cast<int>(skin.vertices.size());
  const int J = static_cast<int>(rest.joints.size());
  ModelArrays a;
  a.v_template.resize(V, 3);
  for (int v = 0; v < V; ++v)
    a.v_template.row(v) = skin.vertices[v].cast<float>().transpose();
  a.shapedirs = shape_directions(rest, moved, skin);
  a.posedirs = RowMatrixXf::Zero(3 * V, 9 * (J - 1));
  a.j_regressor = joint_regressor(rest, skin);
  a.weights = skinning_weights(rest, skin);
  a.parents.assign(parents.begin(), parents.end());
  a.joint_names.assign(names.begin(), names.end());
  a.faces.resize(static_cast<Eigen::Index>(skin.faces.size()), 3);
  for (std::size_t f = 0; f < skin.faces.size(); ++f)
    for (int c = 0; c < 3; ++c)
      a.faces(static_cast<Eigen::Index>(f), c) = skin.faces[f][c];
  return a;
}

}  // namespace smplsynth::body::synth
