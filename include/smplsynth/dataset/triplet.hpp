// Reading the triplets of a generated dataset (layout h5): a split opened through its index
// dataset.h5, blocks of samples as stored (what the network takes), single triplets in model
// vertex order (what pictures and exports take), and the vertex orders between the two
// (docs/format.md, "Shuffled vertices"). Shapes: B samples, V vertices, F faces.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "smplsynth/core/matrix.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/dataset/shard_reader.hpp"

namespace smplsynth::dataset {

// One split of a generated dataset, open for reading.
struct DatasetSplit {
  std::filesystem::path dir;  // the dataset folder, as given
  std::string name;           // "train", "test-seen", ...
  ShardReader reader;
};

// The plan of the dataset in folder `dir` (from dir/dataset.h5); Error naming the folder when it
// has no dataset.h5, as open_dataset_split.
Plan read_dataset_plan(const std::filesystem::path& dir);

// Split `split` of the dataset in folder `dir`, read through its index dir/dataset.h5. Error
// naming the folder when it has no dataset.h5 (not generated, still being generated, or an
// npt-obj tree), naming the split and the known ones when the dataset has no such split, and
// saying so when the split has no triplets.
DatasetSplit open_dataset_split(const std::filesystem::path& dir, std::string_view split);

using IndexBlock = RowMatrixX<std::int32_t>;

// Samples [first, first + B) of a split, in stored vertex order (the identity and the target
// share theirs).
struct TripletBlock {
  RowMatrixXf identity;  // B×3V, metres
  RowMatrixXf pose;      // B×3V, metres
  RowMatrixXf target;    // B×3V, metres: the ground truth, in the identity's order
  IndexBlock triplet;    // B×4: identity id, identity's pose, pose's identity, pose
};
TripletBlock read_triplets(const DatasetSplit& split, std::int64_t first, std::int64_t count);

// The body parameters that made the meshes of `role` (identity or pose; the target is the
// identity's betas in the pose mesh's pose) for samples [first, first + B).
struct ParameterBlock {
  RowMatrixXf betas;  // B×K shape coefficients
  RowMatrixXf pose;   // B×3J axis-angle, radians, joint-major
};
ParameterBlock read_parameters(const DatasetSplit& split, Role role, std::int64_t first,
                               std::int64_t count);

// The stored permutation of `role` (identity or pose; the target shares the identity's) for the
// same samples (B×V: stored vertex k is model vertex permutation(b, k)); Error naming the file
// and sample when an entry is not in [0, V).
IndexBlock read_permutation(const DatasetSplit& split, Role role, std::int64_t first,
                            std::int64_t count);

// Reorders the vertices of B meshes (B×3V, rows of (x,y,z) triples) by per-mesh orders (B×V,
// each a permutation of 0..V−1): gather makes out vertex k = mesh vertex order(b, k); scatter,
// its inverse, makes out vertex order(b, k) = mesh vertex k.
void gather_vertices(const RowMatrixXf& meshes, const IndexBlock& order, RowMatrixXf& out);
void scatter_vertices(const RowMatrixXf& meshes, const IndexBlock& order, RowMatrixXf& out);

// One triplet in model vertex order, so that the dataset's faces apply to all three.
struct Triplet {
  RowMatrixXf identity;  // V×3, metres, model vertex order
  RowMatrixXf pose;      // V×3
  RowMatrixXf target;    // V×3: the identity's shape in the pose mesh's pose
  FaceMatrix faces;      // F×3, 0-based, model vertex order
};

// Sample `row` (in [0, N)) of the split, a shuffled dataset's permutations undone (the target
// uses the identity's). Throws Error naming the file for a row outside [0, N) and a permutation
// entry outside [0, V).
Triplet read_triplet(const DatasetSplit& split, std::int64_t row);

}  // namespace smplsynth::dataset
