// End-to-end checks of a pose-transfer network against a generated dataset's ground truth: PMD
// statistics, baselines on the same triplets, and the seed's robustness checks (D.1 vertex-order
// invariance, D.2 pose-mesh noise). What `smplsynth check` runs (docs/transfer.md).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "smplsynth/transfer/dataset_transfer.hpp"
#include "smplsynth/transfer/npt_network.hpp"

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
};

// Summary of N per-triplet scores (ranked lists of up to `ranked` entries each). Error when
// scores is empty.
PmdSummary summarise_pmd(const std::vector<ScoredTriplet>& scores, int ranked);

struct CheckOptions {
  int batch = 8;                                             // triplets per network call, ≥ 1
  std::vector<double> noise_sigmas{0.0, 0.005, 0.01, 0.02};  // D.2: σ of the pose noise, metres
  std::uint64_t seed = 0;  // of the check's shuffles and noise draws (not the dataset's)
  int ranked = 5;          // how many best and worst triplets to list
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

struct SplitCheck {
  std::string split;
  std::int64_t triplets = 0;
  PmdSummary network;                  // the checked network
  PmdSummary identity_unchanged;       // baseline: the identity mesh itself as the prediction
  std::optional<PmdSummary> baseline;  // a second network on the same triplets (the max-pool
                                       // variant), when given
  OrderCheck order;
  std::vector<NoiseCheck> noise;  // one per CheckOptions::noise_sigmas, in that order
};

// Runs `network` (and `baseline`, when not null) on every triplet of `split`. Each triplet's
// inputs are as stored; a dataset stored shuffled is scored in its stored order (identity and
// target share it). Error when noise_sigmas holds a negative or non-finite value.
SplitCheck check_split(NptNetwork& network, NptNetwork* baseline,
                       const dataset::DatasetSplit& split, const CheckOptions& options);

// One triplet's meshes with the network's answer, for pictures: V×3 each, metres, in model vertex
// order (a shuffled dataset's permutations undone), so that the split's faces fit all four.
struct TripletMeshes {
  RowMatrixXf identity, pose, prediction, target;
};
TripletMeshes transfer_triplet(NptNetwork& network, const dataset::DatasetSplit& split,
                               std::int64_t sample);

}  // namespace smplsynth::transfer
