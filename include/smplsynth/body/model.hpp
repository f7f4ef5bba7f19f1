// An SMPL-family body model: template, blend shapes, joint regressor, skinning weights, skeleton.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "smplsynth/body/family.hpp"
#include "smplsynth/core/matrix.hpp"

namespace smplsynth::body {

// SMPL's 24 joints (docs/design.md §4): names and parents (−1 for the root, the pelvis).
std::span<const std::string> smpl_joint_names();
std::span<const int> smpl_parents();
inline constexpr int kSmplJointCount = 24;
// A pose: 3 axis-angle components per joint, joint-major (root first), radians.
inline constexpr int kSmplPoseSize = 3 * kSmplJointCount;
// A hand's pose in SMPL+H, SMPL-X and MANO: its 15 joints' axis-angles, joint-major, radians.
inline constexpr int kHandPoseSize = 45;

// The arrays of a model in SMPL's layout, float32. Symbols: V vertices, F faces, J joints (root
// included), K shape components (betas), P = 9(J−1) pose-blend features.
struct ModelArrays {
  RowMatrixXf v_template;         // V×3, metres: the rest-pose (T-pose) mesh at betas = 0
  RowMatrixXf shapedirs;          // 3V×K, metres per unit beta; row 3v+c is vertex v, axis c —
                                  // the memory of SMPL's (V,3,K) array
  RowMatrixXf posedirs;           // 3V×P, metres; column p multiplies pose feature p (§4); may
                                  // have 0 columns when the model has no pose correctives
  SparseRowMatrixXf j_regressor;  // J×V: rest joints = J_regressor · v_shaped
  SparseRowMatrixXf weights;      // V×J skinning weights; each row sums to 1
  std::vector<int> parents;       // J; parents[0] = −1, parents[j] < j
  FaceMatrix faces;               // F×3, 0-based vertex indices, counter-clockwise = outward
  std::vector<std::string> joint_names;  // J
  // Hand pose PCA, as smplx reads it: SMPL+H's merged pkl and SMPL-X name each hand's
  // (hands_componentsl/r, hands_meanl/r); MANO has one hand's (hands_components, hands_mean),
  // kept here as the right hand's. Empty (0×0, 0) when the file has none.
  RowMatrixXf hands_components_left;   // 45×45, radians: row i = component i (45 = kHandPoseSize)
  RowMatrixXf hands_components_right;  // 45×45
  Eigen::VectorXf hands_mean_left;     // 45, radians: the mean (relaxed) hand pose
  Eigen::VectorXf hands_mean_right;    // 45
  // E: the last E of shapedirs' K columns are expression components, the first K − E shape
  // (SMPL-X v1.1: 100 of 400, from column 300; v1.0: 10 of 20, from column 10); 0 otherwise.
  int expression_count = 0;
};

namespace detail {
struct ModelData;
}

// A validated model, prepared for the forward pass (packed blend bases, sparse weights). Cheap to
// copy: copies share the immutable data.
class Model {
 public:
  // Checks the arrays against each other: consistent V, J, K, P, E ≤ K; hand PCA 45×45 and 45
  // or empty; finite values; weights rows summing to 1 (±1e-3); parents[0] = −1 and
  // parents[j] < j; face indices in [0, V).
  // Failures throw Error naming `source` and the array, in SMPL's file layout:
  //   "model.pkl: posedirs: expected (6890,3,207), got (6890,3,200)".
  Model(ModelArrays arrays, std::string source);

  const ModelArrays& arrays() const;
  // Where the model came from: a file path, or "default body".
  const std::string& source() const;

  int vertex_count() const;  // V
  int face_count() const;    // F
  int joint_count() const;   // J
  int shape_count() const;   // K: the most betas this model uses (expression included)
  // The published layout whose kinematic tree (parents) this model has; nullopt for a custom one.
  std::optional<ModelFamily> family() const;
  // False when posedirs is absent or all zero: the forward pass then skips the pose blend.
  bool has_pose_blend() const;

  const detail::ModelData& data() const { return *data_; }

 private:
  std::shared_ptr<const detail::ModelData> data_;
};

}  // namespace smplsynth::body
