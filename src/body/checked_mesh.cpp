#include "smplsynth/body/checked_mesh.hpp"


#include "smplsynth/body/mesh_topology.hpp"

namespace smplsynth::body {
namespace {

void add_count(std::vector<std::string>& lines, int count, const std::string& what) {
  if (count > 0) lines.push_back(std::to_string(count) + " " + what);
}

}  // namespace

std::vector<std::string> MeshDefects::warnings() const {
  std::vector<std::string> lines;
  add_count(lines, non_manifold_edges, "non-manifold edges (used by three or more faces)");
  add_count(lines, degenerate_faces, "degenerate faces (collapsed or of zero area)");
  add_count(lines, unreferenced_vertices, "unreferenced vertices (named by no face)");
  return lines;
}

CheckedMesh read_checked_mesh(const std::filesystem::path& path) {
  CheckedMesh checked{io::read_mesh(path), {}};
  const TopologyReport report = analyse_topology(checked.mesh.vertices, checked.mesh.faces);
  checked.defects.non_manifold_edges = report.non_manifold_edges;
  checked.defects.degenerate_faces = report.degenerate_faces;
  checked.defects.unreferenced_vertices = report.unreferenced_vertices;
  return checked;
}

}  // namespace smplsynth::body
