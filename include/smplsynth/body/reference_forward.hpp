// The NPT authors' forward pass: the float64 numpy SMPLModel.update() of their data generator,
// operation for operation, for `generate --preset npt-released` (docs/protocols.md). Slower than
// ForwardPass (forward.hpp) and never batched: it exists to give the same doubles, so that the
// same `%f` text comes out.
#pragma once

#include <span>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/core/matrix.hpp"

namespace smplsynth::body {

// A model's arrays in double, as the file stores them (float32 files are widened exactly).
// Symbols as in model.hpp.
struct ReferenceModel {
  struct Weight {
    int row = 0, col = 0;
    double value = 0.0;
  };
  RowMatrixXd v_template;  // V×3, metres
  RowMatrixXd shapedirs;   // 3V×K, metres per unit beta
  RowMatrixXd posedirs;    // 3V×P, metres (0 columns: no pose blend)
  // J_regressor's nonzeros in the order scipy's csc · dense product visits them: vertex by
  // vertex (column-major), so that each joint sums its vertices in increasing order.
  std::vector<Weight> j_regressor;
  RowMatrixXd weights;  // V×J skinning weights, dense
  std::vector<int> parents;
  int joint_count() const { return static_cast<int>(parents.size()); }
};

// `model`'s float32 arrays widened to double: the reference model of a model that has no file
// (the default body) or whose file is float32.
ReferenceModel reference_model_of(const Model& model);

struct ReferenceBody {
  RowMatrixXd vertices;  // V×3, metres
  RowMatrixXd joints;    // J×3, metres: the chain's translations (the authors do not output them)
};

// One body. betas: K' ≤ K values; pose: 3J axis-angle radians. The steps and their order follow
// the authors' numpy code (reference_forward.cpp); every sum runs in index order in IEEE double,
// without fused multiply-add. Error on bad sizes.
ReferenceBody reference_forward(const ReferenceModel& model, std::span<const double> betas,
                                std::span<const double> pose);

}  // namespace smplsynth::body
