#include "smplsynth/body/self_intersection.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "support/test_data.hpp"
#include "support/test_meshes.hpp"

namespace smplsynth::body {
namespace {

using namespace smplsynth::testing;  // throws_error_with; Mesh and its builders
using Vec3 = Eigen::Vector3d;
using Triangle = std::array<Vec3, 3>;

// ---- meshes built in the test ------------------------------------------------------------------

Vec3 corner(const Mesh& mesh, Eigen::Index f, int k) {
  return mesh.vertices.row(mesh.faces(f, k)).cast<double>().transpose();
}

// A latitude–longitude sphere: two poles and `rings` rings of `segments` vertices, 2·rings·segments
// triangles. rings = 82, segments = 84 gives SMPL's sizes: V = 6890, F = 13776.
Mesh uv_sphere(int rings, int segments) {
  std::vector<Vec3> points = {{0, 1, 0}};
  for (int i = 1; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = std::numbers::pi * i / (rings + 1);
      const double phi = 2 * std::numbers::pi * j / segments;
      points.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta),
                          std::sin(theta) * std::sin(phi));
    }
  points.emplace_back(0, -1, 0);
  const auto id = [&](int ring, int j) { return 1 + (ring - 1) * segments + j % segments; };
  const int south = static_cast<int>(points.size()) - 1;
  std::vector<std::array<int, 3>> triangles;
  for (int j = 0; j < segments; ++j) {
    triangles.push_back({0, id(1, j), id(1, j + 1)});
    triangles.push_back({south, id(rings, j), id(rings, j + 1)});
    for (int i = 1; i < rings; ++i) {
      triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  Mesh mesh = make_mesh(points, triangles);
  orient_away_from(mesh, Vec3::Zero());
  return mesh;
}

// ---- an independent triangle–triangle test: separating axes ----------------------------------

// Two convex sets are disjoint iff some axis separates their projections. For two triangles the
// candidates are both normals, the nine edge×edge directions, and each normal × its own edges
// (the in-plane axes that coplanar pairs need). Exact for small integer coordinates.
bool separated_along(const Vec3& axis, const Triangle& t1, const Triangle& t2) {
  if (axis == Vec3::Zero()) return false;
  double lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
  for (int k = 0; k < 3; ++k) {
    lo1 = std::min(lo1, axis.dot(t1[k]));
    hi1 = std::max(hi1, axis.dot(t1[k]));
    lo2 = std::min(lo2, axis.dot(t2[k]));
    hi2 = std::max(hi2, axis.dot(t2[k]));
  }
  return hi1 < lo2 || hi2 < lo1;
}

bool reference_intersect(const Triangle& t1, const Triangle& t2) {
  std::array<Vec3, 3> e1, e2;
  for (int k = 0; k < 3; ++k) {
    e1[k] = t1[(k + 1) % 3] - t1[k];
    e2[k] = t2[(k + 1) % 3] - t2[k];
  }
  const Vec3 n1 = e1[0].cross(e1[1]), n2 = e2[0].cross(e2[1]);
  std::vector<Vec3> axes = {n1, n2};
  for (int i = 0; i < 3; ++i) {
    axes.push_back(n1.cross(e1[i]));
    axes.push_back(n2.cross(e2[i]));
    for (int j = 0; j < 3; ++j)
      axes.push_back(e1[i].cross(e2[j]));
  }
  for (const Vec3& axis : axes)
    if (separated_along(axis, t1, t2)) return false;
  return true;
}

bool intersect(const Triangle& a, const Triangle& b) {
  return triangles_intersect(a[0], a[1], a[2], b[0], b[1], b[2]);
}

bool is_degenerate(const Triangle& t) {
  return (t[1] - t[0]).cross(t[2] - t[0]) == Vec3::Zero();
}

// The 6 orderings of a triangle's corners (3 rotations × 2 orientations).
std::array<Triangle, 6> orderings(const Triangle& t) {
  return {Triangle{t[0], t[1], t[2]}, Triangle{t[1], t[2], t[0]}, Triangle{t[2], t[0], t[1]},
          Triangle{t[0], t[2], t[1]}, Triangle{t[2], t[1], t[0]}, Triangle{t[1], t[0], t[2]}};
}

// All pairs, O(F²), with the same skipping rules as find_self_intersections.
std::int64_t brute_force_pairs(const Mesh& mesh, std::span<const int> part = {}) {
  std::int64_t count = 0;
  for (Eigen::Index a = 0; a < mesh.faces.rows(); ++a) {
    const Triangle ta{corner(mesh, a, 0), corner(mesh, a, 1), corner(mesh, a, 2)};
    if (is_degenerate(ta)) continue;
    for (Eigen::Index b = a + 1; b < mesh.faces.rows(); ++b) {
      if (!part.empty() && part[a] == part[b]) continue;
      bool shared = false;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          shared |= mesh.faces(a, i) == mesh.faces(b, j);
      const Triangle tb{corner(mesh, b, 0), corner(mesh, b, 1), corner(mesh, b, 2)};
      if (!shared && !is_degenerate(tb) && intersect(ta, tb)) ++count;
    }
  }
  return count;
}

// ---- triangles_intersect
// -------------------------------------------------------------------------

TEST(TrianglesIntersect, SimpleCases) {
  const Triangle flat{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
  // Pierces the interior.
  EXPECT_TRUE(intersect(flat, {Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), Vec3(0.6, 0.3, 1)}));
  // Above it, parallel.
  EXPECT_FALSE(intersect(flat, {Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(0, 2, 1)}));
  // Crosses its plane, but beyond the hypotenuse.
  EXPECT_FALSE(intersect(flat, {Vec3(1.5, 1.5, -1), Vec3(1.5, 1.5, 1), Vec3(2, 2, 0)}));
  // Touches it with one corner on its edge: touching counts.
  EXPECT_TRUE(intersect(flat, {Vec3(1, 0, 0), Vec3(1, -1, 1), Vec3(1, -1, -1)}));
  // Misses by 1e-9 m.
  EXPECT_FALSE(intersect(flat, {Vec3(1, -1e-9, 0), Vec3(1, -1, 1), Vec3(1, -1, -1)}));
}

TEST(TrianglesIntersect, CoplanarCases) {
  const Triangle flat{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
  EXPECT_TRUE(intersect(flat, {Vec3(1, 1, 0), Vec3(3, 1, 0), Vec3(1, 3, 0)}));  // overlap
  EXPECT_TRUE(
      intersect(flat, {Vec3(0.2, 0.2, 0), Vec3(0.5, 0.2, 0), Vec3(0.2, 0.5, 0)}));  // inside
  EXPECT_TRUE(intersect({Vec3(0.2, 0.2, 0), Vec3(0.5, 0.2, 0), Vec3(0.2, 0.5, 0)}, flat));  // holds
  EXPECT_FALSE(intersect(flat, {Vec3(1.1, 1.1, 0), Vec3(3, 1, 0), Vec3(1, 3, 0)}));         // apart
  EXPECT_TRUE(intersect(flat, {Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(3, 1, 0)}));  // corner
  // The same, in a tilted plane (no coordinate plane is special).
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).matrix();
  const auto t = [&](const Triangle& x) { return Triangle{tilt * x[0], tilt * x[1], tilt * x[2]}; };
  EXPECT_TRUE(intersect(t(flat), t({Vec3(0.2, 0.2, 0), Vec3(0.5, 0.2, 0), Vec3(0.2, 0.5, 0)})));
  EXPECT_FALSE(intersect(t(flat), t({Vec3(1.2, 1.2, 0), Vec3(3, 1, 0), Vec3(1, 3, 0)})));
}

TEST(TrianglesIntersect, AgreesWithSeparatingAxesOnAnIntegerGrid) {
  // Corners on {0,1,2,3}³: many touching, collinear-edge and coplanar pairs, all exact in double.
  // Every ordering of both triangles, and both argument orders, must agree with the reference.
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> coordinate(0, 3);
  const auto random_triangle = [&] {
    Triangle t;
    do {
      for (auto& p : t)
        p = Vec3(coordinate(rng), coordinate(rng), coordinate(rng));
    } while (is_degenerate(t));
    return t;
  };
  int hits = 0, coplanar = 0, mismatches = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    Triangle a = random_triangle(), b = random_triangle();
    if (trial % 4 == 0) {  // a quarter in the plane z = 1
      for (auto& p : a)
        p.z() = 1;
      for (auto& p : b)
        p.z() = 1;
      if (is_degenerate(a) || is_degenerate(b)) continue;
    }
    const bool expected = reference_intersect(a, b);
    hits += expected ? 1 : 0;
    const Vec3 n = (a[1] - a[0]).cross(a[2] - a[0]);
    coplanar += n.dot(b[0] - a[0]) == 0 && n.dot(b[1] - a[0]) == 0 && n.dot(b[2] - a[0]) == 0;
    for (const Triangle& x : orderings(a))
      for (const Triangle& y : orderings(b)) {
        if (intersect(x, y) != expected || intersect(y, x) != expected) {
          if (++mismatches <= 5)
            ADD_FAILURE() << "expected " << expected << " for\n"
                          << x[0].transpose() << " | " << x[1].transpose() << " | "
                          << x[2].transpose() << "\n"
                          << y[0].transpose() << " | " << y[1].transpose() << " | "
                          << y[2].transpose();
        }
      }
  }
  EXPECT_EQ(mismatches, 0);
  // The sample covers both answers and the coplanar branch.
  EXPECT_GT(hits, 800);
  EXPECT_LT(hits, 7200);
  EXPECT_GT(coplanar, 800);
}

TEST(TrianglesIntersect, AgreesWithSeparatingAxesOnRandomTriangles) {
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  const auto random_triangle = [&] {
    return Triangle{Vec3(coordinate(rng), coordinate(rng), coordinate(rng)),
                    Vec3(coordinate(rng), coordinate(rng), coordinate(rng)),
                    Vec3(coordinate(rng), coordinate(rng), coordinate(rng))};
  };
  int hits = 0;
  for (int trial = 0; trial < 50000; ++trial) {
    const Triangle a = random_triangle(), b = random_triangle();
    const bool expected = reference_intersect(a, b);
    hits += expected ? 1 : 0;
    ASSERT_EQ(intersect(a, b), expected) << "trial " << trial;
  }
  EXPECT_GT(hits, 5000);
}

// ---- find_self_intersections
// ---------------------------------------------------------------------

TEST(FindSelfIntersections, OneSphereHasNone) {
  const SelfIntersectionReport r =
      find_self_intersections(icosphere(3).vertices, icosphere(3).faces);
  EXPECT_EQ(r.intersecting_pairs, 0);
  EXPECT_TRUE(r.examples.empty());
  const Mesh ring = torus(24, 16);
  EXPECT_EQ(find_self_intersections(ring.vertices, ring.faces).intersecting_pairs, 0);
}

TEST(FindSelfIntersections, SmplSizedSphereHasNone) {
  const Mesh sphere = uv_sphere(82, 84);
  ASSERT_EQ(sphere.vertices.rows(), 6890);
  ASSERT_EQ(sphere.faces.rows(), 13776);
  const auto start = std::chrono::steady_clock::now();
  const SelfIntersectionReport r = find_self_intersections(sphere.vertices, sphere.faces);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.intersecting_pairs, 0);
  RecordProperty("milliseconds", std::to_string(ms));  // no limit here: sanitizer builds are slow
}

TEST(FindSelfIntersections, TwoOverlappingSpheresIntersect) {
  const Mesh a = icosphere(2), b = icosphere(2, 1.0, Vec3(1.0, 0.2, 0.1));
  const Mesh both = combine(a, b);
  const SelfIntersectionReport r = find_self_intersections(both.vertices, both.faces);
  EXPECT_GT(r.intersecting_pairs, 0);
  EXPECT_EQ(r.intersecting_pairs, brute_force_pairs(both));
  ASSERT_EQ(static_cast<int>(r.examples.size()),
            std::min<std::int64_t>(r.intersecting_pairs, SelfIntersectionReport::kMaxExamples));
  EXPECT_TRUE(std::is_sorted(r.examples.begin(), r.examples.end()));
  const int first_of_b = static_cast<int>(a.faces.rows());
  for (const auto& [i, j] : r.examples) {
    EXPECT_LT(i, first_of_b);  // one face of each sphere: neither intersects itself
    EXPECT_GE(j, first_of_b);
  }
}

TEST(FindSelfIntersections, TwoDisjointSpheresDoNot) {
  const Mesh both = combine(icosphere(2), icosphere(2, 1.0, Vec3(2.01, 0, 0)));
  EXPECT_EQ(find_self_intersections(both.vertices, both.faces).intersecting_pairs, 0);
}

// A flat 4×4 sheet on z = 0 and a two-triangle flap hinged at its corner vertex (4,4,0) that
// folds back over the sheet; the flap's second triangle points straight down through face 10
// (cell (1,1), first triangle). Every other contact is between faces sharing a vertex.
Mesh folded_sheet() {
  std::vector<Vec3> points;
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i)
      points.emplace_back(i, j, 0);
  const auto id = [](int i, int j) { return j * 5 + i; };
  std::vector<std::array<int, 3>> triangles;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const Vec3 centroid = (points[id(1, 1)] + points[id(2, 1)] + points[id(2, 2)]) / 3;
  points.push_back(centroid + Vec3(0, 0, 0.5));        // 25
  points.push_back(centroid + Vec3(0.05, 0.05, 0.5));  // 26
  points.push_back(centroid + Vec3(0, 0, -0.5));       // 27
  triangles.push_back({id(4, 4), 25, 26});             // face 32: the flap, from the hinge
  triangles.push_back({25, 27, 26});                   // face 33: down through face 10
  return make_mesh(points, triangles);
}

TEST(FindSelfIntersections, FindsExactlyThePiercingPair) {
  const Mesh sheet = folded_sheet();
  const SelfIntersectionReport r = find_self_intersections(sheet.vertices, sheet.faces);
  EXPECT_EQ(r.intersecting_pairs, 1);
  ASSERT_EQ(r.examples.size(), 1u);
  EXPECT_EQ(r.examples[0], std::make_pair(10, 33));
}

TEST(FindSelfIntersections, SkipsPairsWithTheSamePartLabel) {
  const Mesh sheet = folded_sheet();
  std::vector<int> part(static_cast<std::size_t>(sheet.faces.rows()), 0);
  EXPECT_EQ(find_self_intersections(sheet.vertices, sheet.faces, part).intersecting_pairs, 0);
  part[32] = part[33] = 1;  // the flap is another part
  EXPECT_EQ(find_self_intersections(sheet.vertices, sheet.faces, part).intersecting_pairs, 1);

  const Mesh a = icosphere(2), b = icosphere(2, 1.0, Vec3(1.0, 0.2, 0.1));
  const Mesh both = combine(a, b);
  const std::int64_t unlabelled =
      find_self_intersections(both.vertices, both.faces).intersecting_pairs;
  std::vector<int> sphere(static_cast<std::size_t>(both.faces.rows()), 7);
  EXPECT_EQ(find_self_intersections(both.vertices, both.faces, sphere).intersecting_pairs, 0);
  std::fill(sphere.begin() + a.faces.rows(), sphere.end(), 8);
  EXPECT_EQ(find_self_intersections(both.vertices, both.faces, sphere).intersecting_pairs,
            unlabelled);
}

TEST(FindSelfIntersections, MatchesBruteForceOnATriangleSoup) {
  // Triangles of very different sizes over a shared vertex pool (so many pairs share a vertex),
  // plus a few huge ones and a far-away corner that force the grid to coarsen.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> points;
  for (int v = 0; v < 300; ++v)
    points.emplace_back(unit(rng), unit(rng), unit(rng));
  std::uniform_int_distribution<int> pick(0, 299);
  std::vector<std::array<int, 3>> triangles;
  for (int f = 0; f < 500; ++f) {
    const int a = pick(rng);
    const Vec3 centre = points[a];
    const double size = 0.02 * std::pow(10.0, unit(rng));  // 2 cm to 20 cm
    for (int k = 0; k < 2; ++k)
      points.push_back(centre + size * Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5));
    triangles.push_back(
        {a, static_cast<int>(points.size()) - 2, static_cast<int>(points.size()) - 1});
  }
  for (int f = 0; f < 100; ++f)
    triangles.push_back({pick(rng), pick(rng), pick(rng)});
  std::erase_if(triangles,
                [](const auto& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; });
  triangles.push_back({3, 3, 4});  // collapsed: no plane, skipped
  points.emplace_back(1e4, 0, 0);
  triangles.push_back({5, 6, static_cast<int>(points.size()) - 1});  // 10 km long
  const Mesh soup = make_mesh(points, triangles);
  const SelfIntersectionReport r = find_self_intersections(soup.vertices, soup.faces);
  EXPECT_GT(r.intersecting_pairs, 50);
  EXPECT_EQ(r.intersecting_pairs, brute_force_pairs(soup));
}

TEST(FindSelfIntersections, RejectsBadInput) {
  const Mesh sphere = icosphere(1);
  const std::vector<int> short_labels(5, 0);
  EXPECT_TRUE(throws_error_with(
      [&] { find_self_intersections(sphere.vertices, sphere.faces, short_labels); },
      {"find_self_intersections", "face_part", "expected 80 labels", "got 5"}));
  FaceMatrix bad = sphere.faces;
  bad(7, 1) = 1000;
  EXPECT_TRUE(throws_error_with([&] { find_self_intersections(sphere.vertices, bad); },
                                {"find_self_intersections", "faces", "row 7", "vertex 1000"}));
}

// ---- winding_number / point_inside
// ---------------------------------------------------------------

TEST(PointInside, CentreInsideAndFarPointOutside) {
  const Mesh sphere = icosphere(3);
  EXPECT_NEAR(winding_number(sphere.vertices, sphere.faces, Vec3::Zero()), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(sphere.vertices, sphere.faces, Vec3(2, 0, 0)), 0.0, 1e-9);
  EXPECT_TRUE(point_inside(sphere.vertices, sphere.faces, Vec3::Zero()));
  EXPECT_TRUE(point_inside(sphere.vertices, sphere.faces, Vec3(0.3, -0.5, 0.2)));
  EXPECT_FALSE(point_inside(sphere.vertices, sphere.faces, Vec3(2, 0, 0)));
  EXPECT_FALSE(point_inside(sphere.vertices, sphere.faces, Vec3(0.8, 0.8, 0.0)));
}

TEST(PointInside, PointsJustInsideAndOutsideTheSurface) {
  const Mesh sphere = icosphere(3);
  constexpr double kOffset = 1e-4;  // metres; faces are ~0.15 m across
  for (Eigen::Index f = 0; f < sphere.faces.rows(); f += 37) {
    const Vec3 a = corner(sphere, f, 0), b = corner(sphere, f, 1), c = corner(sphere, f, 2);
    const Vec3 centroid = (a + b + c) / 3, normal = (b - a).cross(c - a).normalized();
    // Across a face centre, an edge midpoint and (radially) a vertex.
    for (const auto& [point, direction] :
         {std::pair{centroid, normal},
          std::pair{Vec3((a + b) / 2), Vec3(((a + b) / 2).normalized())},
          std::pair{a, Vec3(a.normalized())}}) {
      EXPECT_TRUE(point_inside(sphere.vertices, sphere.faces, point - kOffset * direction))
          << "face " << f;
      EXPECT_FALSE(point_inside(sphere.vertices, sphere.faces, point + kOffset * direction))
          << "face " << f;
    }
  }
}

TEST(PointInside, DoesNotDependOnOrientation) {
  Mesh sphere = icosphere(2);
  sphere.faces.col(1).swap(sphere.faces.col(2));
  EXPECT_NEAR(winding_number(sphere.vertices, sphere.faces, Vec3(0.1, 0.2, 0.3)), -1.0, 1e-9);
  EXPECT_TRUE(point_inside(sphere.vertices, sphere.faces, Vec3(0.1, 0.2, 0.3)));
  EXPECT_FALSE(point_inside(sphere.vertices, sphere.faces, Vec3(0.1, 2.0, 0.3)));
}

TEST(PointInside, TorusHoleIsOutside) {
  const Mesh ring = torus(24, 16);
  EXPECT_FALSE(point_inside(ring.vertices, ring.faces, Vec3::Zero()));
  EXPECT_TRUE(point_inside(ring.vertices, ring.faces, Vec3(1, 0, 0)));
  EXPECT_TRUE(point_inside(ring.vertices, ring.faces, Vec3(0, -1.1, 0.1)));
  EXPECT_FALSE(point_inside(ring.vertices, ring.faces, Vec3(0, 0, 0.5)));
}

TEST(PointInside, RejectsBadArrays) {
  const Mesh sphere = icosphere(1);
  EXPECT_TRUE(
      throws_error_with([&] { point_inside(RowMatrixXf::Zero(4, 3), sphere.faces, Vec3::Zero()); },
                        {"winding_number", "faces", "expected [0, 4)"}));
}

}  // namespace
}  // namespace smplsynth::body
