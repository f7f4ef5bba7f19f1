// Bringing an extracted surface to an exact vertex count with even triangles.
#pragma once

#include <functional>

#include "isosurface.hpp"

namespace smplsynth::body::synth {

// Decimates `mesh` (closed, 2-manifold) to exactly `vertex_count` vertices by quadric-error edge
// collapses (Garland & Heckbert 1997, OpenMesh's Decimater) that keep it manifold and never turn a
// face's normal by more than 60°; then evens the triangles with `relax_steps` rounds of tangential
// smoothing, each followed by projecting every vertex back onto the zero set of `distance`.
// Throws Error when the collapses cannot reach the count.
TriangleMesh remesh_to_vertex_count(const TriangleMesh& mesh, int vertex_count,
                                    const std::function<double(const Eigen::Vector3d&)>& distance,
                                    int relax_steps);

// Moves x onto the zero set of `distance` by Newton steps along the (numerical) gradient.
Eigen::Vector3d project_to_surface(const std::function<double(const Eigen::Vector3d&)>& distance,
                                   Eigen::Vector3d x);

}  // namespace smplsynth::body::synth
