// Extracting the zero set of a signed distance function as a closed triangle mesh.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

namespace smplsynth::body::synth {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  // metres
  std::vector<std::array<int, 3>> faces;  // counter-clockwise seen from outside
};

// Samples `distance` (negative inside) on a grid of spacing `step` over [low, high] and extracts
// its zero set by marching tetrahedra: every cube is split into the 6 tetrahedra around its main
// diagonal (Kuhn's triangulation), so neighbouring cubes cut their shared faces the same way and
// the surface is watertight and 2-manifold, with one vertex per crossed grid edge. The box must
// contain the whole inside. Sampling runs in parallel; the result does not depend on threads.
TriangleMesh extract_isosurface(const std::function<double(const Eigen::Vector3d&)>& distance,
                                const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                                double step);

}  // namespace smplsynth::body::synth
