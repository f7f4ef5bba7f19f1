// Poses drawn from Table 5 of the NPT supplementary (docs/design.md §5), and modest animal poses,
// for tests and pictures until the ranges module reads such tables from ranges/*.toml.
#pragma once

#include <Eigen/Core>

#include "smplsynth/core/random.hpp"

namespace smplsynth::testing {

// 72 axis-angle components in radians, each uniform in its Table 5 range (row k = joint k − 1).
Eigen::VectorXf table5_pose(RandomStream& random);

// 99 axis-angle components in radians for SMAL's 33 joints (family.hpp), each N(0, σ²) with σ
// of the joint's group, about the size of the standard deviations of SMALify's walking prior
// (docs/default-animal.md): the root 0 (no global turn), spine 0.08, legs 0.2, neck and head 0.15,
// tail 0.25, jaw 0.1. Not SMAL's ranges: a stand-in until range tables for SMAL exist.
Eigen::VectorXf modest_animal_pose(RandomStream& random);

}  // namespace smplsynth::testing
