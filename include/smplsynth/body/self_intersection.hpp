// Self-intersection of a triangle mesh (a body passing through itself), the triangle–triangle test
// under it, and inside/outside queries against a closed mesh.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

// What find_self_intersections() found.
struct SelfIntersectionReport {
  std::int64_t intersecting_pairs = 0;  // face pairs (i, j), i < j, whose triangles intersect
  // Up to kMaxExamples of those pairs: the smallest in (i, j) order, sorted, so that the examples
  // do not depend on the broad phase.
  std::vector<std::pair<int, int>> examples;
  static constexpr int kMaxExamples = 16;
};

// The face pairs of a mesh whose triangles intersect (touching counts).
//   vertices   V×3 vertex positions, metres (finite)
//   faces      F×3 vertex indices in [0, V)
//   face_part  F part labels (e.g. the body part of each face), or empty for none; when given,
//              pairs of faces with the same label are skipped
//   parts_may_touch  optional, with face_part only: called with two different labels (a, b),
//              a < b; pairs of faces whose labels it accepts are skipped too (e.g. a parent and
//              child body part, which overlap at the joint). Empty: only equal labels are skipped
// Never counted: faces that share a vertex index (neighbours in the mesh always touch), and faces
// with zero area (no plane; exactly zero cross product of two edges). Faces that share a vertex
// *position* under different indices (a split seam) do count.
// Steps: 1. check the input; 2. face bounding boxes in double; 3. a uniform grid of cell ≈ 2× the
// mean edge length (coarsened when it would hold too many cells or entries), each face listed in
// every cell its box overlaps; 4. in each cell, every pair whose boxes overlap and whose overlap's
// lowest corner lies in this cell (so each pair is tested once), not skipped above, goes to
// triangles_intersect().
// Throws Error for bad arrays (check_mesh_arrays) or a face_part of a size other than 0 or F.
SelfIntersectionReport find_self_intersections(
    const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
    std::span<const int> face_part = {}, const std::function<bool(int, int)>& parts_may_touch = {});

// Whether the closed triangles (p1, q1, r1) and (p2, q2, r2) share a point (touching counts).
// Guigue & Devillers, "Fast and Robust Triangle-Triangle Overlap Test Using Orientation
// Predicates", J. Graphics Tools 8(1), 2003: each triangle is first tested against the other's
// plane; otherwise the two segments in which they cut the line of the planes' intersection overlap
// iff two orientation determinants are ≤ 0 (§3 of the paper). Coplanar triangles are tested in 2D
// (§4): an edge of one crosses an edge of the other, or a corner of one lies in the other.
// Double precision without exact predicates: a corner within 1e-12 × (the pair's longest edge) of
// the other plane counts as on it, so pairs coplanar up to rounding (e.g. rotated) are tested as
// coplanar; beyond that, a pair touching within rounding may go either way. Triangles of zero
// area are outside its contract (callers skip them).
bool triangles_intersect(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                         const Eigen::Vector3d& r1, const Eigen::Vector3d& p2,
                         const Eigen::Vector3d& q2, const Eigen::Vector3d& r2);

// The generalised winding number of a point with respect to a mesh (Jacobson, Kavan & Sorkine-
// Hornung, "Robust Inside-Outside Segmentation using Generalized Winding Numbers", SIGGRAPH 2013,
// eq. 5): w = Σ_f Ω_f / 4π, with each triangle's signed solid angle Ω_f from van Oosterom &
// Strackee (1983). For a closed mesh oriented outward w is 1 inside and 0 outside (−1 inside when
// oriented inward); holes make it fractional near them rather than wrong everywhere.
//   vertices  V×3 metres;  faces  F×3 in [0, V);  point  metres
// O(F) per query. Throws Error for bad arrays.
double winding_number(const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
                      const Eigen::Vector3d& point);

// Whether a point lies inside a closed mesh: |winding_number| ≥ 0.5, so it does not depend on the
// mesh's orientation. Points on the surface itself may go either way. Arguments as winding_number.
bool point_inside(const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
                  const Eigen::Vector3d& point);

}  // namespace smplsynth::body
