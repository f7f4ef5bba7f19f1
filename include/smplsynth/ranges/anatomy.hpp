// Anatomical joint limits on SMPL's axes, from a published musculoskeletal model, and the check
// that `ranges validate` runs against them.
//
// Source: the coordinate ranges of OpenSim's full-body model of
//   A. Rajagopal, C. L. Dembia, M. S. DeMers, D. D. Delp, J. L. Hicks, S. L. Delp,
//   "Full-Body Musculoskeletal Model for Muscle-Driven Simulation of Human Gait",
//   IEEE Transactions on Biomedical Engineering 63(10):2068–2079, 2016;
//   model file Rajagopal2015.osim (SimTK project "Full Body Model", opensim-models repository,
//   Models/RajagopalModel/Rajagopal2015.osim; the <range> of each <Coordinate>, in radians).
// The mapping from OpenSim's coordinates (X forward, Y up, Z right; hip/arm angles measured from
// the arm hanging down) to SMPL's axes (x left, y up, z forward; arms horizontal in the rest
// T-pose) is explained per joint in src/ranges/anatomy.cpp and docs/ranges.md.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "smplsynth/ranges/table.hpp"

namespace smplsynth::ranges {

// The anatomical range of one SMPL component (joint, axis), radians, with the model coordinate
// it comes from (e.g. "hip_flexion_r, negated").
struct AnatomicalLimit {
  Component component;
  Bound range;
  std::string_view source;  // the Rajagopal2015.osim coordinate and how it maps
};

// All limits: hips (x, y, z), knees (x), spine1/2/3 (x, y, z), shoulders (x, y, z), elbows (y).
// Components not listed have no anatomical limit here (only the ±180° hard limit applies).
std::span<const AnatomicalLimit> anatomical_limits();

// The limit of one component, if the table above has one.
std::optional<AnatomicalLimit> anatomical_limit(Component component);

// One bound that leaves its anatomical range. Each axis is compared on its own: for a rotation
// about one axis, the axis-angle component (and the Euler angle) is the anatomical angle; for
// combined rotations the comparison is an approximation (docs/ranges.md).
struct AnatomyViolation {
  Component component;
  Bound bound;  // the table's, radians
  AnatomicalLimit limit;
  std::string message;  // "left_knee.x: [-10, 100]° leaves the anatomical range [0, 120]° (...)"
};

// Every bound of `table` that reaches outside its component's anatomical range.
std::vector<AnatomyViolation> check_anatomy(const RangeTable& table);

}  // namespace smplsynth::ranges
