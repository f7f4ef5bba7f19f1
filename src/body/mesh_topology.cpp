#include "smplsynth/body/mesh_topology.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <vector>

#include "smplsynth/core/error.hpp"

namespace smplsynth::body {
namespace {

// A face is degenerate when its height over the longest edge is below this fraction of that edge:
// 2·area ≤ kSliverRatio·(longest edge)². Float32 rounding moves a vertex by ~6e-8 of its
// coordinates, so genuinely collinear corners stored as float land well inside this bound.
constexpr double kSliverRatio = 1e-6;

// Disjoint sets over [0, n) with path halving and union by index (deterministic roots).
class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int find(int i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

bool is_collapsed(const FaceMatrix& faces, Eigen::Index f) {
  const auto a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
  return a == b || b == c || a == c;
}

Eigen::Vector3d corner(const Eigen::Ref<const RowMatrixXf>& vertices, int v) {
  return vertices.row(v).transpose().cast<double>();
}

// A half-edge u→v packed as (min(u,v) << 32 | max(u,v)) << 1 | (u < v): sorting groups the uses
// of each undirected edge together. Indices are < 2³¹, so the key fits in 64 bits.
std::uint64_t half_edge_key(std::int32_t u, std::int32_t v) {
  const auto lo = static_cast<std::uint64_t>(std::min(u, v));
  const auto hi = static_cast<std::uint64_t>(std::max(u, v));
  return ((lo << 32 | hi) << 1) | (u < v ? 1u : 0u);
}

// Step 3: edges, boundary and non-manifold edges, and orientation, from the sorted half-edges.
void count_edges(const FaceMatrix& faces, TopologyReport& report) {
  std::vector<std::uint64_t> half_edges;
  half_edges.reserve(static_cast<std::size_t>(3 * faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    if (is_collapsed(faces, f)) continue;
    for (int k = 0; k < 3; ++k)
      half_edges.push_back(half_edge_key(faces(f, k), faces(f, (k + 1) % 3)));
  }
  std::sort(half_edges.begin(), half_edges.end());
  for (std::size_t begin = 0; begin < half_edges.size();) {
    std::size_t end = begin;
    int forward = 0;
    while (end < half_edges.size() && (half_edges[end] >> 1) == (half_edges[begin] >> 1))
      forward += static_cast<int>(half_edges[end++] & 1u);
    const auto uses = static_cast<int>(end - begin);
    ++report.edges;
    if (uses == 1) ++report.boundary_edges;
    if (uses >= 3) ++report.non_manifold_edges;
    if (uses == 2 && forward != 1) report.consistently_oriented = false;
    begin = end;
  }
}

// The number of fans around one vertex: the components of its link graph, whose nodes are the
// neighbouring vertices and whose edges are the incident faces (face (v,u,w) joins u and w). Two
// faces of one fan share an edge through v, i.e. a link node.
int fan_count(std::vector<std::pair<int, int>>& link, std::vector<int>& nodes) {
  nodes.clear();
  for (const auto& [u, w] : link) {
    nodes.push_back(u);
    nodes.push_back(w);
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  const auto local = [&](int vertex) {
    return static_cast<int>(std::lower_bound(nodes.begin(), nodes.end(), vertex) - nodes.begin());
  };
  UnionFind sets(static_cast<int>(nodes.size()));
  for (const auto& [u, w] : link)
    sets.unite(local(u), local(w));
  int fans = 0;
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
    fans += sets.find(i) == i ? 1 : 0;
  return fans;
}

// Step 4: vertices whose non-collapsed faces form more than one fan.
int count_non_manifold_vertices(const FaceMatrix& faces, int vertex_count) {
  // 4a. Incident faces per vertex, as offsets into one array (CSR).
  std::vector<int> offsets(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    if (!is_collapsed(faces, f))
      for (int k = 0; k < 3; ++k)
        ++offsets[faces(f, k) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> incident(static_cast<std::size_t>(offsets.back()));
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    if (!is_collapsed(faces, f))
      for (int k = 0; k < 3; ++k)
        incident[fill[faces(f, k)]++] = static_cast<int>(f);
  // 4b. Fans per vertex.
  int non_manifold = 0;
  std::vector<std::pair<int, int>> link;
  std::vector<int> nodes;
  for (int v = 0; v < vertex_count; ++v) {
    link.clear();
    for (int i = offsets[v]; i < offsets[v + 1]; ++i) {
      const int f = incident[i];
      const int k = faces(f, 0) == v ? 0 : faces(f, 1) == v ? 1 : 2;
      link.emplace_back(faces(f, (k + 1) % 3), faces(f, (k + 2) % 3));
    }
    if (!link.empty() && fan_count(link, nodes) > 1) ++non_manifold;
  }
  return non_manifold;
}

// Step 2: collapsed and sliver faces, and the signed volume Σ a·(b×c)/6 (divergence theorem).
void measure_faces(const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
                   TopologyReport& report) {
  double six_volume = 0.0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = corner(vertices, faces(f, 0));
    const Eigen::Vector3d b = corner(vertices, faces(f, 1));
    const Eigen::Vector3d c = corner(vertices, faces(f, 2));
    six_volume += a.dot(b.cross(c));
    const double twice_area = (b - a).cross(c - a).norm();
    const double longest2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (is_collapsed(faces, f) || twice_area <= kSliverRatio * longest2) ++report.degenerate_faces;
  }
  report.signed_volume = six_volume / 6.0;
}

// Steps 5–6: components, unreferenced vertices, χ and genus.
void count_components(const FaceMatrix& faces, int vertex_count, TopologyReport& report) {
  UnionFind sets(vertex_count);
  std::vector<char> referenced(static_cast<std::size_t>(vertex_count), 0);
  std::vector<char> in_surface(static_cast<std::size_t>(vertex_count), 0);
  int surface_faces = 0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      referenced[faces(f, k)] = 1;
    if (is_collapsed(faces, f)) continue;
    ++surface_faces;
    for (int k = 0; k < 3; ++k)
      in_surface[faces(f, k)] = 1;
    sets.unite(faces(f, 0), faces(f, 1));
    sets.unite(faces(f, 0), faces(f, 2));
  }
  int surface_vertices = 0;
  for (int v = 0; v < vertex_count; ++v) {
    report.unreferenced_vertices += referenced[v] ? 0 : 1;
    surface_vertices += in_surface[v] ? 1 : 0;
    report.components += in_surface[v] && sets.find(v) == v ? 1 : 0;
  }
  report.euler_characteristic = surface_vertices - report.edges + surface_faces;
  const int twice_genus = 2 * report.components - report.euler_characteristic;
  report.genus = report.is_closed_manifold() && twice_genus % 2 == 0 ? twice_genus / 2 : -1;
}

}  // namespace

void check_mesh_arrays(const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
                       std::string_view where) {
  if (vertices.cols() != 3)
    fail(join_context(where, "vertices"), "expected (V,3), got (" +
                                              std::to_string(vertices.rows()) + "," +
                                              std::to_string(vertices.cols()) + ")");
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    if (!vertices.row(v).allFinite())
      fail(join_context(where, "vertices"),
           "row " + std::to_string(v) + " contains NaN or infinity");
  const Eigen::Index vertex_count = vertices.rows();
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (faces(f, k) < 0 || faces(f, k) >= vertex_count)
        fail(join_context(where, "faces"), "row " + std::to_string(f) + " names vertex " +
                                               std::to_string(faces(f, k)) + ", expected [0, " +
                                               std::to_string(vertex_count) + ")");
}

bool TopologyReport::is_closed_manifold() const {
  return faces > 0 && boundary_edges == 0 && non_manifold_edges == 0 && non_manifold_vertices == 0;
}

std::string TopologyReport::to_string() const {
  std::ostringstream text;
  text << "V " << vertices << ", F " << faces << ", E " << edges << ", euler characteristic "
       << euler_characteristic << ", genus " << genus << ", " << components
       << (components == 1 ? " component; " : " components; ")
       << (is_closed_manifold() ? "closed manifold" : "not a closed manifold") << ", "
       << (consistently_oriented ? "consistently oriented" : "not consistently oriented")
       << "; volume " << signed_volume << " m^3; boundary edges " << boundary_edges
       << ", non-manifold edges " << non_manifold_edges << ", non-manifold vertices "
       << non_manifold_vertices << ", degenerate faces " << degenerate_faces
       << ", unreferenced vertices " << unreferenced_vertices;
  return text.str();
}

TopologyReport analyse_topology(const Eigen::Ref<const RowMatrixXf>& vertices,
                                const FaceMatrix& faces) {
  // 1. Input.
  check_mesh_arrays(vertices, faces, "analyse_topology");
  TopologyReport report;
  report.vertices = static_cast<int>(vertices.rows());
  report.faces = static_cast<int>(faces.rows());
  // 2. Degenerate faces and volume.
  measure_faces(vertices, faces, report);
  // 3. Edges and orientation.
  count_edges(faces, report);
  // 4. Fans.
  report.non_manifold_vertices = count_non_manifold_vertices(faces, report.vertices);
  // 5–6. Components, χ, genus.
  count_components(faces, report.vertices, report);
  return report;
}

}  // namespace smplsynth::body
