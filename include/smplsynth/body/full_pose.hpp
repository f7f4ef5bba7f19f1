// smplx's forward arguments (vchoutas/smplx, body_models.py), in one place: which named pose parts
// a model of each family takes, and the full pose and shape coefficients they make for the forward
// pass. `smplsynth forward --params` and the Python module's Body.forward both go through here.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

enum class Hand { kLeft, kRight };

// One of smplx's pose arguments: a run of the model's joints, B×3·joints axis-angle radians.
struct PosePart {
  std::string_view name;     // "global_orient", "body_pose", "left_hand_pose", ...
  int first_joint = 0;       // the run's first joint
  int joints = 0;            // its length
  std::optional<Hand> hand;  // a hand (PCA coefficients with use_pca); MANO's is the right one
};

// The pose arguments of a model with this family and J, in joint order (smplx's full-pose order):
//   SMPL    global_orient, body_pose (23 joints)
//   SMPL+H  global_orient, body_pose (21), left_hand_pose, right_hand_pose (15 each)
//   SMPL-X  global_orient, body_pose (21), jaw_pose, leye_pose, reye_pose (1 each),
//           left_hand_pose, right_hand_pose (15 each)
//   MANO    global_orient, hand_pose (15)
//   SMAL and custom trees: global_orient, body_pose (J − 1)
std::vector<PosePart> pose_parts(std::optional<ModelFamily> family, int joints);

// Every argument name of smplx's models: all families' pose parts, then betas and expression.
std::span<const std::string_view> smplx_argument_names();

// smplx's hand options, with its defaults.
struct HandPoseOptions {
  bool use_pca = true;          // hand poses are PCA coefficients of the model's hand components
  int num_pca_comps = 6;        // how many, 1..45 (MANO: 45 means axis-angle, as smplx's MANO)
  bool flat_hand_mean = false;  // false: the model's hands_mean is added to the hands (a zero
                                // hand pose is the mean, relaxed hand); true: a zero pose is flat
};

// Columns `part` takes in a model of this family: 3·joints, or num_pca_comps for a hand's PCA.
int part_columns(const PosePart& part, std::optional<ModelFamily> family,
                 const HandPoseOptions& options);

// Named arguments (smplx_argument_names), each B×n; one left out is zeros.
using PoseArguments = std::map<std::string, RowMatrixXf, std::less<>>;

// What the forward pass takes (ForwardPass::run), B bodies.
struct FullPose {
  RowMatrixXf betas;  // B×K' ≤ K: the betas; with an expression, K columns: the betas, zeros up
                      // to K − E, the expression in the last E (model.hpp)
  RowMatrixXf pose;   // B×3J axis-angle radians, joint-major, root first
};

// The full pose as smplx makes it: each part in its joints' columns (a hand's PCA coefficients
// times the first num_pca_comps rows of its hands_components), plus the hands' means unless
// flat_hand_mean (a model without hands_mean: zeros); betas B×K' with K' ≤ K − E and expression
// B×E' with E' ≤ E (SMPL-X). B is the arguments' rows (all the same), 1 when none is given.
// Errors name `where` (a file, or nothing), the argument and the expected shape, e.g.
//   "left_hand_pose: expected (B,6) PCA coefficients (num_pca_comps = 6), got (2,45)".
FullPose full_pose(const Model& model, const PoseArguments& arguments,
                   const HandPoseOptions& options = {}, std::string_view where = {});

}  // namespace smplsynth::body
