#include "smplsynth/body/default_body.hpp"

#include <cstdlib>

#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/data_files.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "synth/body_plan.hpp"
#include "synth/isosurface.hpp"
#include "synth/remesh.hpp"
#include "synth/rig.hpp"

namespace smplsynth::body {
namespace {

constexpr int kVertices = 6890;  // SMPL's count; 2V − 4 = 13776 faces for a closed genus-0 mesh
constexpr double kGridStep = 0.007;  // metres: fine enough for the 3 cm thick hands
constexpr int kRelaxSteps = 30;

synth::ShapeVector mean_shape(std::uint64_t seed) {
  synth::ShapeVector shape{};
  if (seed == 0) return shape;
  RandomStream random(seed, "default-body-mean", 0);
  for (double& s : shape)
    s = 0.5 * random.normal();
  return shape;
}

}  // namespace

Model synthesize_default_body(std::uint64_t seed) {
  // 1. The blueprint, and its skin as a fine isosurface.
  const synth::BodyPlan plan = synth::build_plan(mean_shape(seed));
  const auto distance = [&plan](const Eigen::Vector3d& x) { return synth::body_distance(plan, x); };
  Eigen::Vector3d low(1e9, 1e9, 1e9), high(-1e9, -1e9, -1e9);
  for (const synth::Primitive& p : plan.primitives) {
    const Eigen::Vector3d reach =
        Eigen::Vector3d::Constant(std::max({p.ra, p.rb, p.radii.maxCoeff()}));
    low = low.cwiseMin(p.a - reach).cwiseMin(p.b - reach);
    high = high.cwiseMax(p.a + reach).cwiseMax(p.b + reach);
  }
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(3 * kGridStep);
  const synth::TriangleMesh fine =
      synth::extract_isosurface(distance, low - margin, high + margin, kGridStep);

  // 2. Exactly SMPL's vertex count, with even triangles, on the same surface.
  const synth::TriangleMesh skin =
      synth::remesh_to_vertex_count(fine, kVertices, distance, kRelaxSteps);

  // 3. The rig, in SMPL's layout.
  ModelArrays a;
  a.v_template.resize(kVertices, 3);
  for (int v = 0; v < kVertices; ++v)
    a.v_template.row(v) = skin.vertices[v].cast<float>().transpose();
  a.shapedirs = synth::shape_directions(plan, skin);
  a.posedirs = RowMatrixXf::Zero(3 * kVertices, 9 * (kSmplJointCount - 1));
  a.j_regressor = synth::joint_regressor(plan, skin);
  a.weights = synth::skinning_weights(plan, skin);
  a.parents.assign(smpl_parents().begin(), smpl_parents().end());
  a.joint_names.assign(smpl_joint_names().begin(), smpl_joint_names().end());
  a.faces.resize(static_cast<Eigen::Index>(skin.faces.size()), 3);
  for (std::size_t f = 0; f < skin.faces.size(); ++f)
    for (int c = 0; c < 3; ++c)
      a.faces(static_cast<Eigen::Index>(f), c) = skin.faces[f][c];
  return Model(std::move(a), "default body");
}

std::array<Eigen::Vector3d, kSmplJointCount> default_body_skeleton(std::uint64_t seed) {
  return synth::build_plan(mean_shape(seed)).joints;
}

std::filesystem::path default_model_path() {
  return find_data_path("share/smplsynth/default_body.npz", "SMPLSYNTH_DEFAULT_MODEL",
                        "default body model file",
                        "build it with `smplsynth model synth` and set "
                        "SMPLSYNTH_DEFAULT_MODEL to the file it writes, or pass `model`");
}

Model load_default_model() {
  return load_model(default_model_path());
}

}  // namespace smplsynth::body
