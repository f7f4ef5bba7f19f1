#include "isosurface.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace smplsynth::body::synth {
namespace {

// A grid of samples, x fastest.
struct Grid {
  Eigen::Vector3d low;
  double step = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<double> value{};

  std::int64_t index(int x, int y, int z) const { return (std::int64_t(z) * ny + y) * nx + x; }
  Eigen::Vector3d point(int x, int y, int z) const { return low + step * Eigen::Vector3d(x, y, z); }
};

// Corner c of a cube (bit 0: +x, bit 1: +y, bit 2: +z). The six tetrahedra of Kuhn's
// triangulation walk from corner 0 to corner 7 along the axes in each of the 6 orders.
constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {
    {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

class Extractor {
 public:
  explicit Extractor(const Grid& grid) : grid_(grid) {}

  TriangleMesh run() {
    for (int z = 0; z + 1 < grid_.nz; ++z)
      for (int y = 0; y + 1 < grid_.ny; ++y)
        for (int x = 0; x + 1 < grid_.nx; ++x)
          cube(x, y, z);
    return std::move(mesh_);
  }

 private:
  void cube(int x, int y, int z) {
    std::array<std::int64_t, 8> ids;
    int inside = 0;
    for (int c = 0; c < 8; ++c) {
      ids[c] = grid_.index(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
      inside += grid_.value[ids[c]] < 0;
    }
    if (inside == 0 || inside == 8) return;
    for (const auto& tet : kTetrahedra)
      tetrahedron({ids[tet[0]], ids[tet[1]], ids[tet[2]], ids[tet[3]]});
  }

  Eigen::Vector3d position(std::int64_t id) const {
    const int x = static_cast<int>(id % grid_.nx);
    const int y = static_cast<int>((id / grid_.nx) % grid_.ny);
    const int z = static_cast<int>(id / (std::int64_t(grid_.nx) * grid_.ny));
    return grid_.point(x, y, z);
  }

  // The surface vertex on the grid edge (a, b), made once per edge.
  int edge_vertex(std::int64_t a, std::int64_t b) {
    if (a > b) std::swap(a, b);
    const auto [it, inserted] = edges_.try_emplace({a, b}, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      const double fa = grid_.value[a], fb = grid_.value[b];
      const double t = fa / (fa - fb);
      mesh_.vertices.push_back(position(a) + t * (position(b) - position(a)));
    }
    return it->second;
  }

  void tetrahedron(const std::array<std::int64_t, 4>& v) {
    std::array<std::int64_t, 4> in{}, out{};
    int n_in = 0, n_out = 0;
    for (const std::int64_t id : v)
      (grid_.value[id] < 0 ? in[n_in++] : out[n_out++]) = id;
    if (n_in == 0 || n_out == 0) return;
    Eigen::Vector3d towards_outside = Eigen::Vector3d::Zero();
    for (int i = 0; i < n_out; ++i)
      towards_outside += position(out[i]) / n_out;
    for (int i = 0; i < n_in; ++i)
      towards_outside -= position(in[i]) / n_in;
    if (n_in == 1 || n_out == 1) {
      // One corner apart: one triangle on its three edges.
      const bool lone_inside = n_in == 1;
      const std::int64_t lone = lone_inside ? in[0] : out[0];
      const auto& others = lone_inside ? out : in;
      triangle({edge_vertex(lone, others[0]), edge_vertex(lone, others[1]),
                edge_vertex(lone, others[2])},
               towards_outside);
      return;
    }
    // Two and two: a quad on the four crossed edges, in cyclic order, as two triangles.
    const int q0 = edge_vertex(in[0], out[0]), q1 = edge_vertex(in[0], out[1]);
    const int q2 = edge_vertex(in[1], out[1]), q3 = edge_vertex(in[1], out[0]);
    triangle({q0, q1, q2}, towards_outside);
    triangle({q0, q2, q3}, towards_outside);
  }

  void triangle(std::array<int, 3> f, const Eigen::Vector3d& towards_outside) {
    const auto& p = mesh_.vertices;
    const Eigen::Vector3d normal = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
    if (normal.dot(towards_outside) < 0) std::swap(f[1], f[2]);
    mesh_.faces.push_back(f);
  }

  struct PairHash {
    std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& e) const {
      return std::hash<std::int64_t>()(e.first * 0x9E3779B97F4A7C15ll ^ e.second);
    }
  };
  const Grid& grid_;
  TriangleMesh mesh_;
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, int, PairHash> edges_;
};

}  // namespace

TriangleMesh extract_isosurface(const std::function<double(const Eigen::Vector3d&)>& distance,
                                const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                                double step) {
  // 1. Sample. A sample exactly on the surface would put a mesh vertex on a grid corner, shared by
  //    several edges; nudging it outside keeps every crossing strictly inside its edge.
  Grid grid{.low = low, .step = step};
  grid.nx = static_cast<int>(std::ceil((high.x() - low.x()) / step)) + 1;
  grid.ny = static_cast<int>(std::ceil((high.y() - low.y()) / step)) + 1;
  grid.nz = static_cast<int>(std::ceil((high.z() - low.z()) / step)) + 1;
  grid.value.resize(static_cast<std::size_t>(grid.nx) * grid.ny * grid.nz);
#pragma omp parallel for schedule(dynamic)
  for (int z = 0; z < grid.nz; ++z)
    for (int y = 0; y < grid.ny; ++y)
      for (int x = 0; x < grid.nx; ++x) {
        const double value = distance(grid.point(x, y, z));
        grid.value[grid.index(x, y, z)] = std::abs(value) < 1e-12 ? 1e-12 : value;
      }
  // 2. Extract, cube by cube.
  return Extractor(grid).run();
}

}  // namespace smplsynth::body::synth
