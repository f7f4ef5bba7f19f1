// The skeleton-driven baseline of the seed (C.1): pose transfer with no training. The joints of
// the identity mesh and of the pose mesh are regressed with the model's J_regressor; each joint's
// rotation comes from matching the pose skeleton's bones to the identity's along the kinematic
// tree; the identity mesh is re-posed by linear blend skinning with the model's weights (the
// "binding weights"). Meshes must be in the model's topology (docs/transfer.md, "The skeleton
// baseline", says what joints alone cannot recover).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::transfer {

// The rigid transforms that carry the identity's skeleton into the pose skeleton's pose, joint by
// joint in tree order (parents[j] < j; −1 for the root):
//   identity_joints, pose_joints  J×3, metres
// Steps per joint j, with Q the rotation found for j's parent (identity for the root):
//   1. ≥ 2 child bones that span a plane (the pelvis, spine3 in SMPL): the rotation that best
//      maps the identity's unit bone directions onto the pose's (Kabsch, SVD of 3×3): swing and
//      twist both follow from the bones;
//   2. one child bone (or collinear ones): the smallest rotation that turns Q·(identity bone) onto
//      the pose bone, applied after Q: the swing, with the twist about the bone kept as the
//      parent's (joints carry no twist);
//   3. no child bone (hands, feet, head): Q, the parent's rotation.
// The joint's new position is the parent's new position plus Q·(the identity's bone), so the
// identity keeps its own bone lengths; the root goes to the pose skeleton's root. Returns J
// transforms A_j = [R_j | p'_j − R_j · p_j], which move the identity's part j rigidly.
std::vector<Eigen::Isometry3d> skeleton_transforms(std::span<const int> parents,
                                                   const Eigen::MatrixX3d& identity_joints,
                                                   const Eigen::MatrixX3d& pose_joints);

// Where the skeleton method's joints and binding weights come from.
enum class SkeletonBinding {
  // The data's own: the model's J_regressor on each mesh and the model's skinning weights. On
  // data the model made, an upper bound (an oracle), not the seed's method.
  kOracle,
  // The seed's C.1: the model fitted to each mesh (body::fit_model, from the T-pose) gives the
  // skeletons (the fitted bodies' joints); the identity mesh is bound by bone heat
  // (body::bone_heat_weights) on its skeleton, never by the model's weights.
  kFitted,
};

// Wall seconds of each stage of SkeletonTransfer::transfer, added up over the calls given it
// (what `smplsynth bench skeleton` prints).
struct SkeletonStageSeconds {
  double joints = 0;     // both meshes' joints: regressed (oracle) or the two model fits (C.1)
  double rotations = 0;  // skeleton_transforms
  double binding = 0;    // bone heat on the identity mesh (C.1; 0 for the oracle)
  double skinning = 0;   // the identity re-posed
};

// The method itself, over one model. Holds nothing but the model: safe to share between threads.
class SkeletonTransfer {
 public:
  explicit SkeletonTransfer(body::Model model, SkeletonBinding binding = SkeletonBinding::kOracle);

  // The identity mesh in the pose mesh's pose:
  //   identity, pose  V×3, metres, both in the model's vertex order (V = model.vertex_count())
  // Returns V×3, metres, in the identity's vertex order, its root joint at the pose's. Throws
  // Error naming the mesh ("identity mesh", "pose mesh") and the expected vertex count. With
  // `seconds`, each stage's wall time is added to it.
  RowMatrixXf transfer(const Eigen::Ref<const RowMatrixXf>& identity,
                       const Eigen::Ref<const RowMatrixXf>& pose,
                       SkeletonStageSeconds* seconds = nullptr) const;

  // transfer() on B pairs: identity, pose B×3V (rows of (x,y,z) triples) → out B×3V. The fitted
  // binding runs the pairs side by side, a thread each (its fits are small loops).
  void run(const RowMatrixXf& identity, const RowMatrixXf& pose, RowMatrixXf& out) const;

  const body::Model& model() const { return model_; }

 private:
  body::Model model_;
  SkeletonBinding binding_;
};

}  // namespace smplsynth::transfer
