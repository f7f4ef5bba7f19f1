#include "support/test_meshes.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace smplsynth::testing {
namespace {

Eigen::Vector3d corner(const Mesh& mesh, Eigen::Index f, int k) {
  return mesh.vertices.row(mesh.faces(f, k)).cast<double>().transpose();
}

}  // namespace

Mesh make_mesh(const std::vector<Eigen::Vector3d>& points,
               const std::vector<std::array<int, 3>>& triangles) {
  Mesh mesh{RowMatrixXf(static_cast<Eigen::Index>(points.size()), 3),
            FaceMatrix(static_cast<Eigen::Index>(triangles.size()), 3)};
  for (std::size_t v = 0; v < points.size(); ++v)
    mesh.vertices.row(v) = points[v].cast<float>().transpose();
  for (std::size_t f = 0; f < triangles.size(); ++f)
    mesh.faces.row(f) << triangles[f][0], triangles[f][1], triangles[f][2];
  return mesh;
}

Mesh combine(const Mesh& a, const Mesh& b) {
  Mesh mesh{RowMatrixXf(a.vertices.rows() + b.vertices.rows(), 3),
            FaceMatrix(a.faces.rows() + b.faces.rows(), 3)};
  mesh.vertices << a.vertices, b.vertices;
  mesh.faces << a.faces, (b.faces.array() + static_cast<int>(a.vertices.rows())).matrix();
  return mesh;
}

void orient_away_from(Mesh& mesh, const Eigen::Vector3d& inside, Eigen::Index begin,
                      Eigen::Index end) {
  if (end < 0) end = mesh.faces.rows();
  for (Eigen::Index f = begin; f < end; ++f) {
    const Eigen::Vector3d a = corner(mesh, f, 0), b = corner(mesh, f, 1), c = corner(mesh, f, 2);
    if ((b - a).cross(c - a).dot((a + b + c) / 3 - inside) < 0)
      std::swap(mesh.faces(f, 1), mesh.faces(f, 2));
  }
}

Mesh icosphere(int levels, double radius, const Eigen::Vector3d& centre) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> points;
  for (const double s : {-1.0, 1.0})
    for (const double t : {-phi, phi}) {
      points.emplace_back(s, t, 0);
      points.emplace_back(0, s, t);
      points.emplace_back(t, 0, s);
    }
  for (auto& p : points)
    p.normalize();
  // The 20 faces: triples of mutually nearest vertices.
  double nearest = INFINITY;
  for (int j = 1; j < 12; ++j)
    nearest = std::min(nearest, (points[0] - points[j]).squaredNorm());
  const auto adjacent = [&](int i, int j) {
    return std::abs((points[i] - points[j]).squaredNorm() - nearest) < 1e-9;
  };
  std::vector<std::array<int, 3>> triangles;
  for (int i = 0; i < 12; ++i)
    for (int j = i + 1; j < 12; ++j)
      for (int k = j + 1; k < 12; ++k)
        if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k)) triangles.push_back({i, j, k});
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const auto [it, inserted] =
          midpoints.try_emplace(std::minmax(a, b), static_cast<int>(points.size()));
      if (inserted) points.push_back((points[a] + points[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& [a, b, c] : triangles) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.insert(finer.end(), {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}});
    }
    triangles = std::move(finer);
  }
  for (auto& p : points)
    p = centre + radius * p;
  Mesh mesh = make_mesh(points, triangles);
  orient_away_from(mesh, centre);
  return mesh;
}

Mesh cube(double side, const Eigen::Vector3d& centre) {
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < 8; ++v) {
    Eigen::Vector3d p;
    for (int axis = 0; axis < 3; ++axis)
      p[axis] = centre[axis] + ((v >> axis) & 1 ? 0.5 : -0.5) * side;
    points.push_back(p);
  }
  return make_mesh(points, {{0, 2, 3},
                            {0, 3, 1},  // −z
                            {4, 5, 7},
                            {4, 7, 6},  // +z
                            {0, 1, 5},
                            {0, 5, 4},  // −y
                            {2, 6, 7},
                            {2, 7, 3},  // +y
                            {0, 4, 6},
                            {0, 6, 2},  // −x
                            {1, 3, 7},
                            {1, 7, 5}});  // +x
}

Mesh torus(int n, int m, double big_r, double small_r) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m;
      points.emplace_back((big_r + small_r * std::cos(v)) * std::cos(u),
                          (big_r + small_r * std::cos(v)) * std::sin(u), small_r * std::sin(v));
    }
  const auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  std::vector<std::array<int, 3>> triangles;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  Mesh mesh = make_mesh(points, triangles);
  // Outward = away from the tube's centre line (the circle of radius big_r).
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const Eigen::Vector3d a = corner(mesh, f, 0), b = corner(mesh, f, 1), c = corner(mesh, f, 2);
    const Eigen::Vector3d centroid = (a + b + c) / 3;
    const Eigen::Vector3d axis =
        big_r * Eigen::Vector3d(centroid.x(), centroid.y(), 0).normalized();
    if ((b - a).cross(c - a).dot(centroid - axis) < 0)
      std::swap(mesh.faces(f, 1), mesh.faces(f, 2));
  }
  return mesh;
}

}  // namespace smplsynth::testing
