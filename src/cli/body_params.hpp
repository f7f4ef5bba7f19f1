// The parameter file of `forward`, `render --params` and `export --params`: an npz with betas
// (B,K) and pose (B,3J) axis-angle radians (every joint, root first), or smplx's named arguments
// instead (body/full_pose.hpp: global_orient, body_pose, left_hand_pose, ..., betas, expression,
// with its hand options use_pca, num_pca_comps, flat_hand_mean as 0-d scalars of the file); and
// an optional transl (B,3); float32 or float64.
#pragma once

#include <string>

#include "smplsynth/body/model.hpp"

namespace smplsynth::cli {

struct BodyParams {
  RowMatrixXf betas;   // B×K', K' ≤ K, the model's shape count
  RowMatrixXf pose;    // B×3J, radians
  RowMatrixXf transl;  // B×3, metres (zeros when the file has none)
};

// Reads `path` for `model`. Error naming the file and key for a missing key, pose given with
// smplx's arguments, a dtype other than float32/float64, a shape other than the above, or more
// betas than the model has.
BodyParams read_body_params(const std::string& path, const body::Model& model);

// The B bodies' vertices (each V×3, metres) posed by the forward pass, in the file's order.
std::vector<RowMatrixXf> pose_bodies(const body::Model& model, const BodyParams& params);

}  // namespace smplsynth::cli
