// Random models with SMPL's array sizes, for benchmarks and property tests. Not a body: the
// vertices are a random cloud and the faces only have valid indices.
#pragma once

#include <cstdint>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

struct RandomModelOptions {
  int vertices = 6890;         // V
  int betas = 10;              // K
  int weights_per_vertex = 4;  // nonzero skinning weights per vertex (≤ 24)
  bool pose_blend = true;      // dense random posedirs when true, none when false
  std::uint64_t seed = 0;
};

// SMPL's 24-joint skeleton; vertices uniform in a 1.7 m box; shapedirs ~1 cm and posedirs ~1 mm
// per unit; J_regressor rows are convex combinations of 8 random vertices; F = 2V − 4 faces.
// Deterministic in the options.
Model make_random_model(const RandomModelOptions& options = {});

}  // namespace smplsynth::body
