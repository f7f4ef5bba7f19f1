// One triplet of a generated dataset (identity, pose, target meshes) in model vertex order, so
// that the dataset's faces apply to all three (docs/format.md, "Shuffled vertices").
#pragma once

#include <cstdint>

#include "smplsynth/body/model.hpp"
#include "smplsynth/dataset/shard_reader.hpp"

namespace smplsynth::dataset {

struct Triplet {
  body::RowMatrixXf identity;  // V×3, metres, model vertex order
  body::RowMatrixXf pose;      // V×3
  body::RowMatrixXf target;    // V×3: the identity's shape in the pose mesh's pose
  body::FaceMatrix faces;      // F×3, 0-based, model vertex order
};

// Sample `row` (in [0, N)) of the reader's split. A shuffled dataset's vertices are put back into
// model order: stored vertex k of a mesh is model vertex permutation[k] (the target uses the
// identity's permutation). Throws Error naming the file for a row outside [0, N) and a
// permutation entry outside [0, V).
Triplet read_triplet(const ShardReader& reader, std::int64_t row);

}  // namespace smplsynth::dataset
