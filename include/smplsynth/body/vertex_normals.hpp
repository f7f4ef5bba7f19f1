// Smooth per-vertex normals of a triangle mesh: body geometry, used by the render backends and mesh
// export.
#pragma once

#include <Eigen/Core>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

// Area-weighted vertex normals: each vertex's normalised sum over its faces of
// (b − a) × (c − a), twice the face's area times its unit normal (accumulated in double):
//   vertices  V×3 positions, metres
//   faces     F×3 indices in [0, V), counter-clockwise seen from outside = outward
// Returns V×3 unit vectors (world axes); 0 where the sum vanishes (unreferenced vertices, faces
// that cancel). Indices are not checked (callers check them once).
Eigen::MatrixX3d vertex_normals(const Eigen::Ref<const RowMatrixXf>& vertices,
                                const FaceMatrix& faces);

}  // namespace smplsynth::body
