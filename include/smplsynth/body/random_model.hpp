// Random models with SMPL's array sizes or a family's layout, for benchmarks and property tests.
// Not a body: the vertices are a random cloud and the faces only have valid indices.
#pragma once

#include <cstdint>
#include <optional>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

struct RandomModelOptions {
  int vertices = 6890;         // V (a family's own when `family` is set)
  int betas = 10;              // K (a family's own when `family` is set)
  int weights_per_vertex = 4;  // nonzero skinning weights per vertex (≤ J)
  bool pose_blend = true;      // dense random posedirs when true, none when false
  std::uint64_t seed = 0;
  // A family's exact layout (family.hpp): its V, F, J, parents, joint names, K = shape +
  // expression columns (SMPL-X: 400 = 300 + 100), and hand PCA (SMPL+H, SMPL-X: both hands;
  // MANO: its one). nullopt: SMPL's skeleton with the sizes above, F = 2V − 4.
  std::optional<ModelFamily> family = std::nullopt;
  bool smplx_v1_0 = false;  // SMPL-X: v1.0's 20 shapedirs columns (10 shape + 10 expression)
};

// Vertices uniform in a 1.7 m box; shapedirs ~1 cm and posedirs ~1 mm per unit; J_regressor rows
// are convex combinations of 8 random vertices; hand components a random orthonormal 45×45 basis
// and hand means ~0.2 rad. Deterministic in the options; without `family`, the same model as
// before families were added.
Model make_random_model(const RandomModelOptions& options = {});

}  // namespace smplsynth::body
