// End-to-end checks of pose-transfer methods against a generated dataset's ground truth: PMD
// statistics under three conventions, the seed's baselines on the same triplets (the identity
// left unchanged, the skeleton-driven deformation of C.1, the max-pool network of C.2), D.3's
// identities with details, per-vertex error maps, and the seed's robustness checks of a network
// (D.1 vertex-order invariance, D.2 pose-mesh noise). What `smplsynth check` runs
// (docs/transfer.md).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/transfer/dataset_transfer.hpp"
#include "smplsynth/transfer/identity_details.hpp"
#include "smplsynth/transfer/npt_network.hpp"
#include "smplsynth/transfer/skeleton_transfer.hpp"

namespace smplsynth::transfer {

// One triplet and its score.
struct ScoredTriplet {
  std::int64_t sample = 0;                // row in the split
  std::array<std::int32_t, 4> triplet{};  // identity id, identity's pose, pose's identity, pose
  double pmd = 0.0;                       // m²
};

// The distribution of per-triplet PMD over a split, m².
struct PmdSummary {
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;  // 95th percentile (linear interpolation between ranks)
  double max = 0.0;
  std::vector<ScoredTriplet> worst;  // the highest PMD first
  std::vector<ScoredTriplet> best;   // the lowest PMD first
  std::vector<double> per_triplet;   // N: every triplet's PMD in the order scored (sample order),
                                     // for histograms and paired tests between methods
};

// Summary of N per-triplet scores (ranked lists of up to `ranked` entries each). Error when
// scores is empty.
PmdSummary summarise_pmd(const std::vector<ScoredTriplet>& scores, int ranked);

// A method's outputs for B triplets, each mesh a row of (x,y,z) triples in the stored vertex order.
//   identity  B×3V, metres
//   pose      B×3Vp, metres
//   out       resized to B×3V, metres: the identity in the pose, identity vertex order
using PredictMeshes =
    std::function<void(const RowMatrixXf& identity, const RowMatrixXf& pose, RowMatrixXf& out)>;

// One row of the table of checked methods. check_split's loop, the Markdown's tables and the JSON
// all read the table, so that a method is added by adding its row (standard_methods(), or a
// caller's own rows appended to it).
struct CheckedMethod {
  std::string key;        // its results' name: SplitCheck::method() and the JSON's key
  std::string label;      // its row in the Markdown tables
  PredictMeshes predict;  // what it runs on every block of triplets
  // False for the identity left unchanged: it carries no detail into a pose, so D.3 measures no
  // survival for it.
  bool transfers = true;
  // The method under check, at most one (the network): D.1 and D.2 run on it, and the report's
  // distribution, worst pairs and error map are its; bold in the tables, first in the JSON.
  bool checked = false;
};

// The keys of standard_methods()' rows: check.json's keys, which its readers rely on.
inline constexpr const char* kIdentityUnchangedMethod = "identity_unchanged";
inline constexpr const char* kSkeletonMethod = "skeleton";  // the oracle (SkeletonBinding)
inline constexpr const char* kSkeletonFitMethod = "skeleton_fit";  // the seed's C.1
inline constexpr const char* kBaselineMethod = "baseline";
inline constexpr const char* kNetworkMethod = "network";

// The method a report is about: the checked one, else the skeleton method (subject_of errs when
// the table has neither, or two checked methods).
const CheckedMethod& subject_of(std::span<const CheckedMethod> methods);

// What `smplsynth check` runs on every triplet. The skeleton method is always run (it needs no
// training, only the dataset's model, which D.3 uses too); the networks when given.
struct CheckMethods {
  const SkeletonTransfer& skeleton;  // the oracle: the model's own joints and weights (the model
                                     // the dataset was made with)
  NptNetwork* network = nullptr;     // the checked network: D.1, D.2 and the error map are its
  NptNetwork* maxpool = nullptr;     // baseline: the max-pool variant (seed C.2)
  // The networks' weights files as the user named them, for their labels ({}: a caller may leave
  // them out of its braces without -Wmissing-field-initializers).
  std::string network_weights{};
  std::string maxpool_weights{};
  const SkeletonTransfer* skeleton_fit = nullptr;  // the seed's C.1 (SkeletonBinding::kFitted)
};

// "NPT original (`W`)": the label of a network of `variant` loaded from `weights`.
std::string network_label(NptVariant variant, std::string_view weights);

// The table of `methods`, in the report's order (the seed's Table 4's, then the oracle): the
// identity left unchanged, the seed's C.1, the max-pool baseline and the checked network (each
// when given), and last the skeleton oracle, an upper bound on data the model made.
// The rows run `methods`' skeleton and networks, which must outlive them.
std::vector<CheckedMethod> standard_methods(const CheckMethods& methods);

struct CheckOptions {
  int batch = 8;                                             // triplets per network call, ≥ 1
  std::vector<double> noise_sigmas{0.0, 0.005, 0.01, 0.02};  // D.2: σ of the pose noise, metres
  std::uint64_t seed = 0;  // of the check's shuffles and noise draws (not the dataset's)
  int ranked = 5;          // how many best and worst triplets to list
  // D.3: the sizes of the bumps added to each identity; nullopt skips D.3.
  std::optional<DetailRange> details = DetailRange{};
  int worst_parts = 5;  // body parts listed under the error map
  // Called with the number of triplets just finished; may be empty.
  std::function<void(std::int64_t)> progress;
};

// D.1, seed Fig. 3: both inputs shuffled — the identity by π, the pose mesh by an independent σ
// (Fisher–Yates from RandomStream(seed, "check.order.identity"/"check.order.pose", sample)).
// The original NPT pairs pose vertex k with identity vertex k, so it is invariant only as far as
// training made it (NPT trains on shuffled pairs); the max-pool variant is invariant exactly.
struct OrderCheck {
  // pmd(π⁻¹ · net(π·identity, σ·pose), net(identity, pose)), mean and max over the triplets, m².
  double invariance_mean = 0.0;
  double invariance_max = 0.0;
  // The PMD a wrong vertex correspondence would give: for each unshuffled output O, the expected
  // pmd(O, ρ·O) over random orders ρ, 2·(mean over x, y, z of the variance over vertices);
  // mean over the triplets, m².
  double correspondence_scale = 0.0;
  // invariance_mean / correspondence_scale: 0 for an invariant network, ~1 for one whose answer
  // follows the pose mesh's vertex order (or any order but the identity's).
  double invariance_ratio = 0.0;
  // The shuffled run's output scored against the target in the identity's shuffled order (π) and
  // in the pose mesh's (σ), means over the triplets, m². A trained network answers in identity
  // order: the first is about its unshuffled PMD, the second about correspondence_scale.
  double identity_order_pmd = 0.0;
  double pose_order_pmd = 0.0;
  bool follows_identity_order = false;  // identity_order_pmd < pose_order_pmd
  bool passed = false;                  // invariance_ratio ≤ kInvarianceRatioLimit
};

// The most a shuffle may move an invariant network's output, as a fraction of a wrong
// correspondence (OrderCheck::invariance_ratio).
inline constexpr double kInvarianceRatioLimit = 0.1;

// D.2, seed Fig. 4: Gaussian noise N(0, σ²) on every coordinate of the pose mesh
// (RandomStream(seed, "check.noise", sample); σ = 0 is the unchanged input).
struct NoiseCheck {
  double sigma = 0.0;     // metres
  double pmd_mean = 0.0;  // m², the network's output against the target
};

// D.3 for one method: its outputs on the identities with details (identity_details.hpp) against
// the detailed ground truths.
struct DetailCheck {
  double pmd_mean = 0.0;  // m², NPT's convention, mean over the triplets
  // Per region (kDetailRegionNames order), the mean over the triplets of detail_survival(); empty
  // when the region had no bump, and for the identity left unchanged (it transfers nothing).
  std::array<std::optional<double>, kDetailRegionCount> survival;
};

// One method's scores on a split.
struct MethodCheck {
  PmdSummary pmd;                     // NPT's PMD per triplet, m²
  double mean_vertex_error = 0.0;     // metres, mean over the triplets (metrics.hpp)
  double scaled_pmd = 0.0;            // unitless, mean over the triplets (metrics.hpp)
  std::optional<DetailCheck> detail;  // D.3, when CheckOptions::details is set
};

// A body part's share of an error map.
struct PartError {
  std::string part;         // the model's joint name
  double mean_error = 0.0;  // metres: the map's mean over the part's vertices
};

// An error map as drawn beside the report (file names relative to the report).
struct ErrorMapFiles {
  std::string ply;  // the model's rest mesh, vertices coloured by the mean error
  std::string png;  // front and back renders of the same
};

// Where a method fails: the per-vertex error (vertex_errors(), metres) averaged over a split's
// triplets, in model vertex order, for drawing on the model's rest mesh.
struct ErrorMap {
  std::string method;                  // its method's key (CheckedMethod::key)
  Eigen::VectorXd mean_error;          // V, metres
  std::vector<PartError> worst_parts;  // the CheckOptions::worst_parts largest, highest first
  std::optional<ErrorMapFiles> files;  // once drawn (`smplsynth check --report`)
};

// One method's scores, under its row's key (CheckedMethod::key).
struct KeyedMethodCheck {
  std::string key;
  MethodCheck check;
};

struct SplitCheck {
  std::string split;
  std::int64_t triplets = 0;
  std::vector<KeyedMethodCheck> methods;  // one per row of the table, in its order
  std::optional<OrderCheck> order;        // of the checked method, when the table has one
  std::vector<NoiseCheck> noise;          // likewise: one per CheckOptions::noise_sigmas, in order
  ErrorMap error_map;                     // of the table's subject_of()

  // The scores of the method called `key`; nullptr when the table had no such row.
  const MethodCheck* find(std::string_view key) const;
  // The same; an error when the table had no such row.
  const MethodCheck& method(std::string_view key) const;
};

// Runs every method of `methods` on every triplet of `split`, which must have been made with
// `model`. Each triplet's inputs are as stored; a dataset stored shuffled is scored in its stored
// order (identity and target share it). Error when noise_sigmas holds a negative or non-finite
// value, for a bad DetailRange, and for meshes not of the model's size.
SplitCheck check_split(const body::Model& model, std::span<const CheckedMethod> methods,
                       const dataset::DatasetSplit& split, const CheckOptions& options);

// The same for standard_methods(methods), over the skeleton method's model.
SplitCheck check_split(const CheckMethods& methods, const dataset::DatasetSplit& split,
                       const CheckOptions& options);

// One triplet's meshes with a method's answer, for pictures and the report's viewer: V×3 each,
// metres, in model vertex order (a shuffled dataset's permutations undone), so that the split's
// faces fit all four. `predict` is any method's (a CheckedMethod's); the network's overload runs
// the network alone.
struct TripletMeshes {
  RowMatrixXf identity, pose, prediction, target;
};
TripletMeshes transfer_triplet(const PredictMeshes& predict, const dataset::DatasetSplit& split,
                               std::int64_t sample);
TripletMeshes transfer_triplet(NptNetwork& network, const dataset::DatasetSplit& split,
                               std::int64_t sample);

// The methods' outputs with a user's mesh as the identity (D.3 with, e.g., a FAUST registration:
// no ground truth), onto the pose mesh of triplet `sample` of `split`; model vertex order.
//   identity  V×3, metres, in the model's topology (body::require_model_topology)
struct UserTransfer {
  RowMatrixXf pose;                    // V×3, the pose mesh
  RowMatrixXf skeleton;                // V×3, the skeleton method's output
  std::optional<RowMatrixXf> network;  // V×3, the network's, when there is one
};
UserTransfer transfer_user_identity(const CheckMethods& methods,
                                    const Eigen::Ref<const RowMatrixXf>& identity,
                                    const dataset::DatasetSplit& split, std::int64_t sample);

}  // namespace smplsynth::transfer
