#include "smplsynth/render/layout.hpp"

#include <algorithm>
#include <vector>

namespace smplsynth::render {

void place_side_by_side(std::span<SceneObject> objects, const Eigen::Vector3d& right,
                        double gap_fraction) {
  // 1. Each object's extent along `right`.
  std::vector<double> low(objects.size(), 0.0), high(objects.size(), 0.0);
  double widest = 0.0, total = 0.0, centres = 0.0;
  int counted = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].vertices.rows() == 0) continue;
    const Eigen::VectorXd along = objects[i].vertices.cast<double>() * right;
    low[i] = along.minCoeff();
    high[i] = along.maxCoeff();
    widest = std::max(widest, high[i] - low[i]);
    total += high[i] - low[i];
    centres += 0.5 * (low[i] + high[i]);
    ++counted;
  }
  if (counted == 0) return;

  // 2. The row's width, gaps included.
  const double gap = gap_fraction * widest;
  total += gap * (counted - 1);

  // 3. Each object where the row puts it.
  double start = centres / counted - 0.5 * total;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].vertices.rows() == 0) continue;
    const Eigen::RowVector3f shift = ((start - low[i]) * right).transpose().cast<float>();
    objects[i].vertices.rowwise() += shift;
    start += high[i] - low[i] + gap;
  }
}

}  // namespace smplsynth::render
