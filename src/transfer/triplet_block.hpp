// Reading a split's triplets in blocks, as the network takes them (B×3V rows of coordinates):
// what transfer_split and check_split share.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/transfer/dataset_transfer.hpp"

namespace smplsynth::transfer {

using IndexBlock = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Samples [first, first + count) of a split, in stored vertex order (the identity and the target
// share theirs). V vertices.
struct TripletBlock {
  body::RowMatrixXf identity;  // count×3V, metres
  body::RowMatrixXf pose;      // count×3V, metres
  body::RowMatrixXf target;    // count×3V, metres: the ground truth, in the identity's order
  IndexBlock triplet;          // count×4: identity id, identity's pose, pose's identity, pose
};

TripletBlock read_triplets(const DatasetSplit& split, std::int64_t first, std::int64_t count);

// The stored permutation of `role` (identity or pose; the target shares the identity's) for the
// same samples (count×V: stored vertex k is model vertex permutation(b, k)); Error naming the file
// and sample when an entry is not in [0, V).
IndexBlock read_permutation(const DatasetSplit& split, dataset::Role role, std::int64_t first,
                            std::int64_t count);

// Reorders the vertices of B meshes (B×3V, rows of (x,y,z) triples) by per-mesh orders (B×V,
// each a permutation of 0..V−1): gather makes out vertex k = mesh vertex order(b, k); scatter,
// its inverse, makes out vertex order(b, k) = mesh vertex k.
void gather_vertices(const body::RowMatrixXf& meshes, const IndexBlock& order,
                     body::RowMatrixXf& out);
void scatter_vertices(const body::RowMatrixXf& meshes, const IndexBlock& order,
                      body::RowMatrixXf& out);

// pmd (metrics.hpp) of every row: prediction and target are B×3V blocks of meshes in the same
// vertex order, metres → B values, m².
std::vector<double> pmd_per_row(const body::RowMatrixXf& prediction,
                                const body::RowMatrixXf& target);

}  // namespace smplsynth::transfer
