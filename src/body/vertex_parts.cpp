#include "smplsynth/body/vertex_parts.hpp"

namespace smplsynth::body {

std::vector<std::int32_t> vertex_parts(const SparseRowMatrixXf& weights) {
  std::vector<std::int32_t> part(std::size_t(weights.rows()), 0);
  for (Eigen::Index v = 0; v < weights.outerSize(); ++v) {
    float best = 0.0f;
    bool found = false;
    // Inner indices run in increasing joint order, so a strict > keeps the lowest of a tie.
    for (SparseRowMatrixXf::InnerIterator it(weights, v); it; ++it)
      if (!found || it.value() > best) {
        best = it.value();
        part[std::size_t(v)] = std::int32_t(it.col());
        found = true;
      }
  }
  return part;
}

}  // namespace smplsynth::body
