// The SMPL forward pass: blend shapes, joint regression, forward kinematics and linear blend
// skinning, exactly as docs/design.md §4 (the reference smplx `lbs`).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

// The forward pass of B bodies. Symbols as in model.hpp; B bodies.
struct BodyBatch {
  RowMatrixXf vertices;    // B×3V, metres: row b holds body b's vertices as (x,y,z) triples
  RowMatrixXf joints;      // B×3J, metres: posed joint positions (chain translation + transl)
  RowMatrixXf transforms;  // B×16J: joint j's world transform G_j, 4×4 row-major, rotation and
                           // posed joint position (transl included); row 3 is (0,0,0,1)
  int size() const { return static_cast<int>(vertices.rows()); }
};

// Rows the caller holds for the forward pass of B bodies to write, each as BodyBatch's: a block
// of a larger batch's rows, say.
struct BodyRows {
  Eigen::Ref<RowMatrixXf> vertices;    // B×3V
  Eigen::Ref<RowMatrixXf> joints;      // B×3J
  Eigen::Ref<RowMatrixXf> transforms;  // B×16J
};

// One body's forward pass.
struct Body {
  RowMatrixXf vertices;    // V×3, metres
  RowMatrixXf joints;      // J×3, metres
  RowMatrixXf transforms;  // J×16: G_j as in BodyBatch
};

// A reusable forward pass over one model: holds the scratch buffers, so that repeated calls with
// batches no larger than before allocate nothing. Not thread-safe (one per thread); each call is
// itself parallel (OpenMP) over blend tiles, bodies and vertex blocks.
//
// Every output element is computed by the same sequence of floating-point operations whatever
// the batch size, the body's position in the batch or the thread count, so results are bit-for-
// bit reproducible on a given machine (docs/design.md §3).
class ForwardPass {
 public:
  explicit ForwardPass(Model model);
  ~ForwardPass();
  ForwardPass(ForwardPass&&) noexcept;
  ForwardPass& operator=(ForwardPass&&) noexcept;

  // betas:  B×K' shape coefficients, K' ≤ K (the first K' components are used; the rest are 0)
  // pose:   B×3J axis-angle radians, joint-major; columns 0..2 are the global orientation
  // transl: B×3 metres, or 0 columns for none
  // Bad shapes throw Error. `out` is resized to B rows.
  void run(const Eigen::Ref<const RowMatrixXf>& betas, const Eigen::Ref<const RowMatrixXf>& pose,
           const Eigen::Ref<const RowMatrixXf>& transl, BodyBatch& out);
  // The same into rows the caller holds, which must have B rows of BodyRows' columns.
  void run(const Eigen::Ref<const RowMatrixXf>& betas, const Eigen::Ref<const RowMatrixXf>& pose,
           const Eigen::Ref<const RowMatrixXf>& transl, BodyRows out);

  const Model& model() const;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> workspace_;
};

// Batched convenience (allocates a ForwardPass). Arguments as ForwardPass::run.
BodyBatch forward_batch(const Model& model, const Eigen::Ref<const RowMatrixXf>& betas,
                        const Eigen::Ref<const RowMatrixXf>& pose,
                        const Eigen::Ref<const RowMatrixXf>& transl = RowMatrixXf(0, 3));

// One body: betas K' ≤ K values, pose 3J radians, transl metres. Bit-identical to the same body
// in a batch.
Body forward_body(const Model& model, const Eigen::Ref<const Eigen::VectorXf>& betas,
                  const Eigen::Ref<const Eigen::VectorXf>& pose,
                  const Eigen::Vector3f& transl = Eigen::Vector3f::Zero());

}  // namespace smplsynth::body
