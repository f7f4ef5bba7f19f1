#include "smplsynth/body/random_model.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <span>
#include <vector>

#include "smplsynth/body/full_pose.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"

namespace smplsynth::body {
namespace {

// The sizes and the tree of the model to make.
struct RandomLayout {
  int V, F, K;
  std::span<const int> parents;
  std::span<const std::string> joint_names;
};

RandomLayout layout_of(const RandomModelOptions& options) {
  if (!options.family)
    return {options.vertices, 2 * options.vertices - 4, options.betas, smpl_parents(),
            smpl_joint_names()};
  const FamilyLayout& family = family_layout(*options.family);
  const bool v1_0 = options.smplx_v1_0 && family.family == ModelFamily::kSmplx;
  return {family.vertices, family.faces,
          v1_0 ? kSmplxV10ShapeColumns : family.shape + family.expression, family.parents,
          family.joint_names};
}

// One hand's PCA: a random orthonormal 45×45 basis (rows) and a mean pose ~0.2 rad per angle.
void add_random_hand(ModelArrays& a, Hand hand, std::uint64_t seed) {
  RandomStream random(seed, "random-model-hand", hand == Hand::kLeft ? 0 : 1);
  Eigen::MatrixXd gaussian(kHandPoseSize, kHandPoseSize);
  for (Eigen::Index i = 0; i < gaussian.size(); ++i)
    gaussian.data()[i] = random.normal();
  const Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian).householderQ();
  Eigen::VectorXf mean(kHandPoseSize);
  for (Eigen::Index i = 0; i < mean.size(); ++i)
    mean[i] = static_cast<float>(0.2 * random.normal());
  (hand == Hand::kLeft ? a.hands_components_left : a.hands_components_right) = basis.cast<float>();
  (hand == Hand::kLeft ? a.hands_mean_left : a.hands_mean_right) = mean;
}

}  // namespace

Model make_random_model(const RandomModelOptions& options) {
  const RandomLayout layout = layout_of(options);
  const int V = layout.V, K = layout.K, J = static_cast<int>(layout.parents.size());
  if (V < 3 || K < 0 || options.weights_per_vertex < 1 || options.weights_per_vertex > J)
    fail("random model", "expected at least 3 vertices, K >= 0 and 1.." + std::to_string(J) +
                             " weights per vertex");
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

  a.parents.assign(layout.parents.begin(), layout.parents.end());
  a.joint_names.assign(layout.joint_names.begin(), layout.joint_names.end());
  a.faces.resize(layout.F, 3);
  for (int f = 0; f < layout.F; ++f)
    for (int c = 0; c < 3; ++c)
      a.faces(f, c) = (f / 2 + c) % V;
  a.expression_count = expression_count_of(options.family, K);
  for (const PosePart& part : pose_parts(options.family, J))
    if (part.hand) add_random_hand(a, *part.hand, options.seed);
  return Model(std::move(a), "random model (seed " + std::to_string(options.seed) + ")");
}

}  // namespace smplsynth::body
