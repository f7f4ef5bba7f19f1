// Running the NPT network over one split of a dataset made by `smplsynth generate` (layout h5),
// scoring every triplet against its target and storing the predictions (docs/transfer.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/transfer/npt_network.hpp"

namespace smplsynth::transfer {

// The root attributes that mark a predictions file (docs/transfer.md).
inline constexpr std::string_view kPredictionsFormat = "smplsynth-transfer-predictions";
inline constexpr std::int64_t kPredictionsFormatVersion = 1;

struct SplitTransferRequest {
  std::filesystem::path out;  // the predictions file to write (an .h5 name)
  int batch = 8;              // triplets per network call (≥ 1)
  // Recorded in the file's attributes: the weights, as named by the user, and their SHA-256.
  std::string weights_name;
  std::string weights_sha256;
  // Called with the number of triplets just finished; may be empty.
  std::function<void(std::int64_t)> progress;
};

struct SplitTransferResult {
  std::int64_t triplets = 0;  // N, the split's samples
  double pmd_mean = 0.0;      // mean over the triplets of pmd(prediction, target), m²
};

// For every triplet n of the split: prediction_n = network(identity_n, pose_n), and
// pmd_n = pmd(prediction_n, target_n) (the identity and the target share their vertex order, also
// when the dataset shuffles vertices). Writes request.out (docs/transfer.md):
//   vertices (N,V,3) float32, metres: the predictions in model vertex order (a shuffled
//                                     identity's permutation undone), so that `faces` applies
//   faces    (F,3) int32:             the dataset's faces, 0-based, model vertex order
//   pmd      (N,) float64, m²:        per triplet
//   triplet  (N,4) int32:             identity, identity's pose, pose mesh's identity, pose
// Atomic: the file appears complete or not at all. Reads and writes `batch` triplets at a time,
// so memory does not grow with N.
SplitTransferResult transfer_split(NptNetwork& network, const dataset::DatasetSplit& split,
                                   const SplitTransferRequest& request);

}  // namespace smplsynth::transfer
