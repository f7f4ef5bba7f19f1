// The built-in default body: a procedural, SMPL-compatible human model made by smplsynth itself,
// so the tool runs with no downloaded model (the official SMPL files cannot be redistributed).
// docs/default-body.md describes it: mesh, skeleton, weights, regressor and shape space.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

// Builds the default body: V = 6890, F = 13776, SMPL's 24 joints, 10 shape components, zero
// pose correctives (posedirs (6890,3,207) of zeros). Deterministic: the same seed gives the same
// arrays, bit for bit. Seed 0 is the default body; other seeds move its proportions a little
// (a different mean person). Takes a few seconds.
Model synthesize_default_body(std::uint64_t seed = 0);

// The default body's skeleton at rest (betas 0): joint positions in metres, SMPL order. The
// model's J_regressor reproduces them from v_template.
std::array<Eigen::Vector3d, kSmplJointCount> default_body_skeleton(std::uint64_t seed = 0);

// The default body's model file, written at build time by `smplsynth model synth` and installed
// beside the executable: $SMPLSYNTH_DEFAULT_MODEL if set, else share/smplsynth/default_body.npz
// in the executable's folder or its parent. Throws Error naming the places it looked.
std::filesystem::path default_model_path();

// load_model(default_model_path()).
Model load_default_model();

}  // namespace smplsynth::body
