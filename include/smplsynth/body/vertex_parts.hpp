// Body-part labels of a model's vertices, from its skinning weights: what the part pass of a
// render, part-coloured exports and the scene views colour by.
#pragma once

#include <cstdint>
#include <vector>

#include "smplsynth/core/matrix.hpp"

namespace smplsynth::body {

// The body part of each vertex: the joint with the largest skinning weight (ties: the lowest
// joint index; a vertex without weights: joint 0).
//   weights  V×J skinning weights (the model's `weights`, J = 24), sparse rows
// Returns V indices in [0, J).
std::vector<std::int32_t> vertex_parts(const SparseRowMatrixXf& weights);

}  // namespace smplsynth::body
