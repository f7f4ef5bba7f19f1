#include "smplsynth/transfer/metrics.hpp"

#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth::transfer {

double pmd(const Eigen::Ref<const body::RowMatrixXf>& prediction,
           const Eigen::Ref<const body::RowMatrixXf>& target) {
  if (prediction.cols() != 3 || target.cols() != 3 || prediction.rows() != target.rows() ||
      prediction.rows() == 0)
    fail("pmd", "expected two V×3 meshes with the same V ≥ 1, got " +
                    std::to_string(prediction.rows()) + "×" + std::to_string(prediction.cols()) +
                    " and " + std::to_string(target.rows()) + "×" + std::to_string(target.cols()));
  // 1. Each mesh's bounding-box centre (both are centred on their own, as NPT evaluates).
  const Eigen::RowVector3d shift =
      ((prediction.colwise().minCoeff() + prediction.colwise().maxCoeff()) -
       (target.colwise().minCoeff() + target.colwise().maxCoeff()))
          .cast<double>() /
      2.0;
  // 2. Σ over vertices and coordinates of the centred difference squared, in double.
  double sum = 0.0;
  for (Eigen::Index v = 0; v < prediction.rows(); ++v)
    sum +=
        ((prediction.row(v).cast<double>() - target.row(v).cast<double>()) - shift).squaredNorm();
  return sum / (3.0 * static_cast<double>(prediction.rows()));
}

}  // namespace smplsynth::transfer
