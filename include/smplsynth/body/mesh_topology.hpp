// Combinatorial and orientation checks of a triangle mesh: edges, boundaries, manifoldness, Euler
// characteristic, genus, orientation and enclosed volume.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

// What analyse_topology() found. Symbols: V vertices, F faces, E edges, C components.
//
// A face whose three indices are not distinct ("collapsed") has no well-defined edges; it counts
// as degenerate and takes no part in E, χ, C, fans or orientation. Every other face does, even when
// it is geometrically degenerate (zero area), because its connectivity is still meaningful.
struct TopologyReport {
  int vertices = 0;               // V: rows of the vertex array
  int faces = 0;                  // F: rows of the face array
  int edges = 0;                  // E: distinct undirected edges of the non-collapsed faces
  int boundary_edges = 0;         // edges used by exactly one face
  int non_manifold_edges = 0;     // edges used by three or more faces
  int non_manifold_vertices = 0;  // vertices whose faces form two or more fans (a bowtie)
  int components = 0;             // C: connected pieces (faces joined through shared vertices)
  int euler_characteristic = 0;  // χ = V′ − E + F′ over the non-collapsed faces F′ and the
                                 // vertices V′ they use (unreferenced vertices left out)
  int genus = -1;                // g = C − χ/2, summed over the components (for C = 1 the usual
                                 // genus); −1 unless is_closed_manifold() and χ is even (odd χ
                                 // means a non-orientable surface)
  bool consistently_oriented = true;  // every edge with two faces is used once in each direction
                                      // (edges with three or more faces are not judged here)
  double signed_volume = 0.0;  // m³: Σ_f (a·(b×c))/6; > 0 for a closed mesh oriented outward
                               // (counter-clockwise seen from outside), < 0 when inward
  int degenerate_faces = 0;    // collapsed faces, and faces with 2·area ≤ 1e-6·(longest edge)²
  int unreferenced_vertices = 0;  // vertices that no face names

  // No boundary, no non-manifold edge or vertex, and at least one face: every edge has exactly two
  // faces and every vertex one closed fan (degenerate faces and orientation aside).
  bool is_closed_manifold() const;
  // One line, e.g. "V 8, F 12, E 18, χ 2, genus 0, 1 component; closed manifold, consistently
  // oriented; volume 1 m³; ...".
  std::string to_string() const;
};

// Checks the arrays of a triangle mesh; `where` starts each message.
//   vertices  V×3 vertex positions, metres: must be finite
//   faces     F×3 vertex indices: must lie in [0, V)
// Throws Error, e.g. "analyse_topology: faces: row 3 names vertex 10, expected [0, 8)".
void check_mesh_arrays(const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
                       std::string_view where);

// Analyses a triangle mesh.
//   vertices  V×3 vertex positions, metres (finite)
//   faces     F×3 vertex indices in [0, V), counter-clockwise = outward
// Steps: 1. check the input; 2. collapsed and degenerate faces, signed volume; 3. sort the
// half-edges to count edges, boundaries, non-manifold edges and orientation; 4. fans per vertex;
// 5. components (union–find); 6. χ and genus.
// Bad arrays throw Error (check_mesh_arrays).
TopologyReport analyse_topology(const Eigen::Ref<const RowMatrixXf>& vertices,
                                const FaceMatrix& faces);

}  // namespace smplsynth::body
