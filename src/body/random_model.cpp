#include "smplsynth/body/random_model.hpp"

#include <algorithm>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"

namespace smplsynth::body {

Model make_random_model(const RandomModelOptions& options) {
  const int V = options.vertices, K = options.betas, J = kSmplJointCount;
  if (V < 3 || K < 0 || options.weights_per_vertex < 1 || options.weights_per_vertex > J)
    fail("random model", "expected at least 3 vertices, K >= 0 and 1..24 weights per vertex");
  RandomStream random(options.seed, "random-model", 0);
  ModelArrays a;

  a.v_template.resize(V, 3);
  for (int v = 0; v < V; ++v)
    for (int c = 0; c < 3; ++c)
      a.v_template(v, c) = static_cast<float>(random.uniform(-0.85, 0.85));
  a.shapedirs.resize(3 * V, K);
  for (Eigen::Index i = 0; i < a.shapedirs.size(); ++i)
    a.shapedirs.data()[i] = static_cast<float>(0.01 * random.normal());
  a.posedirs.resize(3 * V, options.pose_blend ? 9 * (J - 1) : 0);
  for (Eigen::Index i = 0; i < a.posedirs.size(); ++i)
    a.posedirs.data()[i] = static_cast<float>(0.001 * random.normal());

  std::vector<Eigen::Triplet<float>> regressor, weights;
  for (int j = 0; j < J; ++j)
    for (int n = 0; n < 8; ++n)
      regressor.emplace_back(j, static_cast<int>(random.next_u64() % V), 0.125f);
  for (int v = 0; v < V; ++v) {
    // Distinct joints, weights w_i / Σw so each row sums to 1.
    std::vector<int> joints(J);
    for (int j = 0; j < J; ++j)
      joints[j] = j;
    std::vector<double> w(options.weights_per_vertex);
    double total = 0.0;
    for (int s = 0; s < options.weights_per_vertex; ++s) {
      std::swap(joints[s], joints[s + random.next_u64() % (J - s)]);
      w[s] = 0.05 + random.uniform();
      total += w[s];
    }
    for (int s = 0; s < options.weights_per_vertex; ++s)
      weights.emplace_back(v, joints[s], static_cast<float>(w[s] / total));
  }
  a.j_regressor.resize(J, V);
  a.j_regressor.setFromTriplets(regressor.begin(), regressor.end());  // duplicates add up
  a.weights.resize(V, J);
  a.weights.setFromTriplets(weights.begin(), weights.end());

  a.parents.assign(smpl_parents().begin(), smpl_parents().end());
  a.joint_names.assign(smpl_joint_names().begin(), smpl_joint_names().end());
  a.faces.resize(2 * V - 4, 3);
  for (int f = 0; f < 2 * V - 4; ++f)
    for (int c = 0; c < 3; ++c)
      a.faces(f, c) = (f / 2 + c) % V;
  return Model(std::move(a), "random model (seed " + std::to_string(options.seed) + ")");
}

}  // namespace smplsynth::body
