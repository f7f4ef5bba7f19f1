#include "smplsynth/body/rotation.hpp"

#include <cmath>

namespace smplsynth::body {

Eigen::Matrix3d rodrigues(const Eigen::Vector3d& axis_angle) {
  // 1. θ² and the two coefficients a = sin θ / θ, b = (1 − cos θ) / θ².
  //    Below θ² = 1e-6 the series' next terms (θ⁶/5040, θ⁶/40320) are below 1e-20: exact in double.
  const double theta2 = axis_angle.squaredNorm();
  double a = 0.0;
  double b = 0.0;
  if (theta2 < 1e-6) {
    a = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0;
    b = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  // 2. K = [ω]×, and R = I + a K + b K².
  Eigen::Matrix3d k;
  k << 0.0, -axis_angle.z(), axis_angle.y(),  //
      axis_angle.z(), 0.0, -axis_angle.x(),   //
      -axis_angle.y(), axis_angle.x(), 0.0;
  return Eigen::Matrix3d::Identity() + a * k + b * (k * k);
}

}  // namespace smplsynth::body
