// The one validating reader for meshes a user brings (transfer --identity/--pose, render MESH...):
// io::read_mesh, then the defects that matter for pose transfer and rendering, counted.
//
// Policy (docs/transfer.md, "Imported meshes"):
//   NaN or infinite coordinates  error   (no defined geometry: read_mesh refuses, with the count)
//   face indices out of range    error   (read_mesh refuses)
//   non-manifold edges           warning (NPT reads vertices, not connectivity; renders draw them)
//   degenerate faces             warning (collapsed or zero-area: draw nothing, change no vertex)
//   unreferenced vertices        warning (transferred like the others, drawn nowhere)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "smplsynth/io/mesh_file.hpp"

namespace smplsynth::body {

// What the warnings count (body/mesh_topology.hpp defines each).
struct MeshDefects {
  int non_manifold_edges = 0;     // edges used by three or more faces
  int degenerate_faces = 0;       // collapsed faces and faces of (near) zero area
  int unreferenced_vertices = 0;  // vertices no face names

  // One line per nonzero count, e.g. "3 non-manifold edges (used by three or more faces)".
  std::vector<std::string> warnings() const;
};

struct CheckedMesh {
  io::TriangleMesh mesh;
  MeshDefects defects;
};

// Reads `path` (.obj, .ply, .off) and counts its defects. Throws the Errors of io::read_mesh.
CheckedMesh read_checked_mesh(const std::filesystem::path& path);

}  // namespace smplsynth::body
