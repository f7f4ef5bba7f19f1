#include "support/model_checks.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace smplsynth::testing {

RowMatrixXf shaped_rest(const body::Model& model, const Eigen::VectorXf& betas) {
  const Eigen::VectorXf flat = Eigen::Map<const Eigen::VectorXf>(model.arrays().v_template.data(),
                                                                 3 * model.vertex_count()) +
                               model.arrays().shapedirs * betas;
  return Eigen::Map<const RowMatrixXf>(flat.data(), model.vertex_count(), 3);
}

::testing::AssertionResult is_partition_of_unity(const SparseRowMatrixXf& weights, int most) {
  for (Eigen::Index v = 0; v < weights.rows(); ++v) {
    const int nonzeros = weights.outerIndexPtr()[v + 1] - weights.outerIndexPtr()[v];
    if (nonzeros > most)
      return ::testing::AssertionFailure() << "row " << v << " has " << nonzeros << " nonzeros";
    double sum = 0;
    for (SparseRowMatrixXf::InnerIterator it(weights, v); it; ++it) {
      if (!(it.value() > 0))
        return ::testing::AssertionFailure() << "row " << v << " has weight " << it.value();
      sum += it.value();
    }
    if (std::abs(sum - 1) > 1e-5)
      return ::testing::AssertionFailure() << "row " << v << " sums to " << sum;
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult regressor_reproduces(const body::Model& model,
                                                std::span<const Eigen::Vector3d> skeleton,
                                                double tolerance, double reach) {
  const SparseRowMatrixXf& r = model.arrays().j_regressor;
  const RowMatrixXf& v = model.arrays().v_template;
  for (int j = 0; j < model.joint_count(); ++j) {
    const std::string& name = model.arrays().joint_names[j];
    Eigen::Vector3d joint = Eigen::Vector3d::Zero();
    double sum = 0;
    for (SparseRowMatrixXf::InnerIterator it(r, j); it; ++it) {
      const Eigen::Vector3d p = v.row(it.col()).transpose().cast<double>();
      if (!(it.value() > 0))
        return ::testing::AssertionFailure() << name << ": weight " << it.value();
      if ((p - skeleton[j]).norm() > reach)
        return ::testing::AssertionFailure() << name << ": vertex " << it.col() << " is "
                                             << (p - skeleton[j]).norm() << " m away";
      joint += double(it.value()) * p;
      sum += it.value();
    }
    if (std::abs(sum - 1) > 1e-5) return ::testing::AssertionFailure() << name << ": sum " << sum;
    if ((joint - skeleton[j]).norm() > tolerance)
      return ::testing::AssertionFailure()
             << name << ": regressed " << (joint - skeleton[j]).norm() << " m from the joint";
  }
  return ::testing::AssertionSuccess();
}

std::vector<int> largest_weight_parts(const body::Model& model) {
  const SparseRowMatrixXf& w = model.arrays().weights;
  std::vector<int> label(model.vertex_count(), -1);
  for (int v = 0; v < model.vertex_count(); ++v) {
    float best = -1;
    for (SparseRowMatrixXf::InnerIterator it(w, v); it; ++it)
      if (it.value() > best) best = it.value(), label[v] = static_cast<int>(it.col());
  }
  return label;
}

std::vector<int> part_region_counts(const body::Model& model) {
  const std::vector<int> label = largest_weight_parts(model);
  std::vector<std::vector<int>> neighbours(model.vertex_count());
  for (int f = 0; f < model.face_count(); ++f)
    for (int c = 0; c < 3; ++c)
      neighbours[model.arrays().faces(f, c)].push_back(model.arrays().faces(f, (c + 1) % 3));
  std::vector<int> regions(model.joint_count(), 0);
  std::vector<bool> seen(model.vertex_count(), false);
  for (int start = 0; start < model.vertex_count(); ++start) {
    if (seen[start]) continue;
    ++regions[label[start]];
    std::queue<int> queue;
    queue.push(start);
    seen[start] = true;
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop();
      for (const int u : neighbours[v])
        if (!seen[u] && label[u] == label[v]) seen[u] = true, queue.push(u);
    }
  }
  return regions;
}

std::vector<int> mid_bone_vertices(const RowMatrixXf& rest, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, double radius) {
  const Eigen::Vector3d axis = (b - a).normalized(), middle = (a + b) / 2;
  std::vector<int> found;
  for (int i = 0; i < rest.rows(); ++i) {
    const Eigen::Vector3d p = rest.row(i).transpose().cast<double>();
    const double along = (p - middle).dot(axis);
    if (std::abs(along) <= 0.03 && (p - middle - along * axis).norm() <= radius) found.push_back(i);
  }
  return found;
}

double worst_edge_ratio(const FaceMatrix& faces, const RowMatrixXf& rest, const RowMatrixXf& f) {
  double worst = 0;
  for (Eigen::Index i = 0; i < faces.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      const int a = faces(i, c), b = faces(i, (c + 1) % 3);
      worst = std::max(worst,
                       double((f.row(a) - f.row(b)).norm() / (rest.row(a) - rest.row(b)).norm()));
    }
  return worst;
}

}  // namespace smplsynth::testing
