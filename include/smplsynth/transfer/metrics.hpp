// How close a transferred mesh is to its ground truth (DESIGN.md §5).
#pragma once

#include <Eigen/Core>

#include "smplsynth/body/model.hpp"

namespace smplsynth::transfer {

// Point-wise mesh distance (PMD) of NPT (Wang et al. 2020, §4): the mean over the V vertices and
// the 3 coordinates of (prediction − target)², each mesh first centred on its own bounding box.
//   prediction: V×3, metres (the network's output, identity vertex order)
//   target:     V×3, metres (the ground truth, the same vertex order)
// Returns m², accumulated in double; papers print it ×10⁴ (seed Table 4: NPT 1.1 seen poses).
// Error when the shapes differ or V = 0.
double pmd(const Eigen::Ref<const body::RowMatrixXf>& prediction,
           const Eigen::Ref<const body::RowMatrixXf>& target);

}  // namespace smplsynth::transfer
