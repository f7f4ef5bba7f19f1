// Axis-angle rotations (SMPL's pose parameters).
#pragma once

#include <Eigen/Core>

namespace smplsynth::body {

// Rodrigues' formula: the rotation of axis-angle vector ω (radians; |ω| = angle, ω/|ω| = axis),
//   R = I + (sin θ / θ) K + ((1 − cos θ) / θ²) K²,   θ = |ω|,  K = [ω]× (the cross-product matrix).
// Near θ = 0 both coefficients come from their Taylor series (to θ⁴), so tiny angles keep full
// relative precision and θ = 0 gives exactly I. (smplx adds 1e-8 to ω instead, which is off by
// ~1e-8 for every small rotation.)
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& axis_angle);

}  // namespace smplsynth::body
