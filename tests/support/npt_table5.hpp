// Poses drawn from Table 5 of the NPT supplementary (docs/design.md §5), for tests and pictures
// until the ranges module reads such tables from ranges/*.toml.
#pragma once

#include <Eigen/Core>

#include "smplsynth/core/random.hpp"

namespace smplsynth::testing {

// 72 axis-angle components in radians, each uniform in its Table 5 range (row k = joint k − 1).
Eigen::VectorXf table5_pose(RandomStream& random);

}  // namespace smplsynth::testing
