#include "smplsynth/body/self_intersection.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "smplsynth/body/mesh_topology.hpp"
#include "smplsynth/core/error.hpp"

namespace smplsynth::body {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

// ---- narrow phase: Guigue & Devillers (2003) -------------------------------------------------

// Corners closer to a plane than this fraction of the pair's longest edge count as on it. Double
// rounding of coordinates that are coplanar in exact arithmetic (e.g. rotated) is ~1e-16 of their
// size, so such pairs take the coplanar branch; real meshes never place corners this close.
constexpr double kCoplanarTolerance = 1e-12;

double longest_edge(const std::array<Vec3, 3>& t1, const std::array<Vec3, 3>& t2) {
  double longest2 = 0.0;
  for (int k = 0; k < 3; ++k)
    longest2 = std::max({longest2, (t1[k] - t1[(k + 1) % 3]).squaredNorm(),
                         (t2[k] - t2[(k + 1) % 3]).squaredNorm()});
  return std::sqrt(longest2);
}

// The orientations n·(x − origin) of a triangle's corners x against the plane through `origin`
// with normal n (= orient3d of the plane's triangle and x), snapped to 0 within the tolerance.
std::array<double, 3> plane_distances(const Vec3& origin, const Vec3& normal,
                                      const std::array<Vec3, 3>& corners, double scale) {
  const double tolerance = kCoplanarTolerance * normal.norm() * scale;
  std::array<double, 3> d;
  for (int k = 0; k < 3; ++k) {
    d[k] = normal.dot(corners[k] - origin);
    if (std::abs(d[k]) <= tolerance) d[k] = 0.0;
  }
  return d;
}

// ((b−a)×(c−a))·(d−a): > 0 when d lies on the side of plane (a,b,c) that its normal
// (b−a)×(c−a) points to, i.e. where (a,b,c) is seen counter-clockwise. Six times the signed volume
// of the tetrahedron (a,b,c,d).
double orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a);
}

// > 0 when (a, b, c) turns counter-clockwise.
double orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

// Whether closed segments [a,b] and [c,d] in the plane share a point.
bool segments_intersect_2d(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double abc = orient2d(a, b, c), abd = orient2d(a, b, d);
  const double cda = orient2d(c, d, a), cdb = orient2d(c, d, b);
  if (((abc > 0 && abd < 0) || (abc < 0 && abd > 0)) &&
      ((cda > 0 && cdb < 0) || (cda < 0 && cdb > 0)))
    return true;  // a proper crossing
  // Otherwise they meet only if an endpoint of one lies on the other.
  const auto on_segment = [](const Vec2& p, const Vec2& q, const Vec2& x) {
    return x.x() >= std::min(p.x(), q.x()) && x.x() <= std::max(p.x(), q.x()) &&
           x.y() >= std::min(p.y(), q.y()) && x.y() <= std::max(p.y(), q.y());
  };
  return (abc == 0 && on_segment(a, b, c)) || (abd == 0 && on_segment(a, b, d)) ||
         (cda == 0 && on_segment(c, d, a)) || (cdb == 0 && on_segment(c, d, b));
}

// Whether x lies in the closed triangle t (either orientation).
bool point_in_triangle_2d(const Vec2& x, const std::array<Vec2, 3>& t) {
  const double s0 = orient2d(t[0], t[1], x), s1 = orient2d(t[1], t[2], x);
  const double s2 = orient2d(t[2], t[0], x);
  return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

// §4 of the paper, written as its plain definition: coplanar triangles overlap iff an edge of one
// crosses an edge of the other, or one lies inside the other (then its corner does). The points
// are projected onto the coordinate plane most parallel to theirs (dropping the normal's largest
// component), which keeps the triangles non-degenerate.
bool coplanar_triangles_intersect(const std::array<Vec3, 3>& t1, const std::array<Vec3, 3>& t2,
                                  const Vec3& normal) {
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  std::array<Vec2, 3> a, b;
  for (int k = 0; k < 3; ++k) {
    a[k] = Vec2(t1[k][u], t1[k][v]);
    b[k] = Vec2(t2[k][u], t2[k][v]);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_intersect_2d(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3])) return true;
  return point_in_triangle_2d(a[0], b) || point_in_triangle_2d(b[0], a);
}

// The paper's final test, with the triangles in canonical form: p1 alone on the positive side of
// (p2,q2,r2) (or on it) and p2 alone on the positive side of (p1,q1,r1) (or on it). Then both
// triangles cut the line L = π1 ∩ π2 in intervals [i, j] and [k, l], and the intervals overlap
// iff k ≤ j and i ≤ l; each comparison is the sign of one orientation determinant (eq. 2–3).
bool canonical_intervals_overlap(const Vec3& p1, const Vec3& q1, const Vec3& r1, const Vec3& p2,
                                 const Vec3& q2, const Vec3& r2) {
  if (orient3d(q1, p2, p1, q2) > 0) return false;
  if (orient3d(p1, p2, r1, r2) > 0) return false;
  return true;
}

// Given T1 = (p1,q1,r1) in canonical form, puts T2's lone vertex first (p2) and orients T1 so that
// p2 lies on its positive side: swapping q1 and r1 flips T1's plane (and keeps p1 alone on the
// positive side of T2, whose orientation is unchanged). d* are T2's orientations against π1.
bool intersect_with_t2_canonical(const Vec3& p1, const Vec3& q1, const Vec3& r1, const Vec3& p2,
                                 const Vec3& q2, const Vec3& r2, double dp2, double dq2, double dr2,
                                 const std::array<Vec3, 3>& t1, const std::array<Vec3, 3>& t2,
                                 const Vec3& n1) {
  if (dp2 > 0) {
    if (dq2 > 0) return canonical_intervals_overlap(p1, r1, q1, r2, p2, q2);
    if (dr2 > 0) return canonical_intervals_overlap(p1, r1, q1, q2, r2, p2);
    return canonical_intervals_overlap(p1, q1, r1, p2, q2, r2);
  }
  if (dp2 < 0) {
    if (dq2 < 0) return canonical_intervals_overlap(p1, q1, r1, r2, p2, q2);
    if (dr2 < 0) return canonical_intervals_overlap(p1, q1, r1, q2, r2, p2);
    return canonical_intervals_overlap(p1, r1, q1, p2, q2, r2);
  }
  if (dq2 < 0) {
    if (dr2 >= 0) return canonical_intervals_overlap(p1, r1, q1, q2, r2, p2);
    return canonical_intervals_overlap(p1, q1, r1, p2, q2, r2);
  }
  if (dq2 > 0) {
    if (dr2 > 0) return canonical_intervals_overlap(p1, r1, q1, p2, q2, r2);
    return canonical_intervals_overlap(p1, q1, r1, q2, r2, p2);
  }
  if (dr2 > 0) return canonical_intervals_overlap(p1, q1, r1, r2, p2, q2);
  if (dr2 < 0) return canonical_intervals_overlap(p1, r1, q1, r2, p2, q2);
  return coplanar_triangles_intersect(t1, t2, n1);
}

// ---- broad phase: a uniform grid ---------------------------------------------------------------

struct Box {
  Vec3 lo, hi;
};

bool boxes_overlap(const Box& a, const Box& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

// A grid of dims[0]×dims[1]×dims[2] cubic cells of side `cell` from `origin`; the faces listed in
// each cell, CSR: entries[start[c] .. start[c+1]) in increasing face order.
struct FaceGrid {
  Vec3 origin;
  double cell = 0.0;
  std::array<std::int64_t, 3> dims{};
  std::vector<std::int64_t> start;
  std::vector<int> entries;
  std::vector<std::array<std::int64_t, 3>> lo_cell, hi_cell;  // F: each face's cell range

  std::int64_t coordinate(double x, int axis) const {
    const double c = std::floor((x - origin[axis]) / cell);
    return static_cast<std::int64_t>(std::clamp(c, 0.0, static_cast<double>(dims[axis] - 1)));
  }
  std::int64_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return (z * dims[1] + y) * dims[0] + x;
  }
};

// The grid's size limits: at most this many cells, and this many (cell, face) entries, per face
// (plus a floor), so a few huge faces or a far-away vertex coarsen the grid instead of exhausting
// memory.
constexpr double kCellsPerFace = 8.0;
constexpr double kEntriesPerFace = 64.0;
constexpr double kMinimumBudget = 4096.0;

// Step 3: lays the grid over the active faces' boxes.
FaceGrid build_grid(const std::vector<Box>& boxes, const std::vector<int>& active,
                    double mean_edge) {
  FaceGrid grid;
  Box bounds{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
  for (const int f : active) {
    bounds.lo = bounds.lo.cwiseMin(boxes[f].lo);
    bounds.hi = bounds.hi.cwiseMax(boxes[f].hi);
  }
  grid.origin = bounds.lo;
  const double budget = static_cast<double>(active.size());
  const double max_cells = std::max(kMinimumBudget, kCellsPerFace * budget);
  const double max_entries = std::max(kMinimumBudget, kEntriesPerFace * budget);
  grid.cell = 2.0 * mean_edge;
  grid.lo_cell.resize(boxes.size());
  grid.hi_cell.resize(boxes.size());
  for (;;) {
    // 3a. Cells: coarsen until the grid is small enough.
    const Vec3 extent = (bounds.hi - bounds.lo) / grid.cell;
    const double cells =
        (std::floor(extent.x()) + 1) * (std::floor(extent.y()) + 1) * (std::floor(extent.z()) + 1);
    if (cells > max_cells) {
      grid.cell *= std::max(1.01, std::cbrt(cells / max_cells));
      continue;
    }
    for (int k = 0; k < 3; ++k)
      grid.dims[k] = static_cast<std::int64_t>(extent[k]) + 1;
    // 3b. Entries: coarsen again if the faces would be listed too often.
    double entries = 0.0;
    for (const int f : active) {
      double spans = 1.0;
      for (int k = 0; k < 3; ++k) {
        grid.lo_cell[f][k] = grid.coordinate(boxes[f].lo[k], k);
        grid.hi_cell[f][k] = grid.coordinate(boxes[f].hi[k], k);
        spans *= static_cast<double>(grid.hi_cell[f][k] - grid.lo_cell[f][k] + 1);
      }
      entries += spans;
    }
    if (entries > max_entries && cells > 1) {
      grid.cell *= 2.0;
      continue;
    }
    break;
  }
  // 3c. Counting sort of the (cell, face) entries.
  const std::int64_t cell_count = grid.dims[0] * grid.dims[1] * grid.dims[2];
  grid.start.assign(static_cast<std::size_t>(cell_count) + 1, 0);
  const auto for_each_cell = [&](int f, auto&& visit) {
    const auto& lo = grid.lo_cell[f];
    const auto& hi = grid.hi_cell[f];
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
          visit(grid.index(x, y, z));
  };
  for (const int f : active)
    for_each_cell(f, [&](std::int64_t c) { ++grid.start[c + 1]; });
  for (std::int64_t c = 0; c < cell_count; ++c)
    grid.start[c + 1] += grid.start[c];
  grid.entries.resize(static_cast<std::size_t>(grid.start.back()));
  std::vector<std::int64_t> fill(grid.start.begin(), grid.start.end() - 1);
  for (const int f : active)
    for_each_cell(f, [&](std::int64_t c) { grid.entries[fill[c]++] = f; });
  return grid;
}

bool share_a_vertex(const FaceMatrix& faces, int a, int b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (faces(a, i) == faces(b, j)) return true;
  return false;
}

// Keeps the kMaxExamples smallest pairs, sorted.
void record(SelfIntersectionReport& report, std::pair<int, int> pair) {
  ++report.intersecting_pairs;
  auto& examples = report.examples;
  if (static_cast<int>(examples.size()) == SelfIntersectionReport::kMaxExamples &&
      !(pair < examples.back()))
    return;
  examples.insert(std::lower_bound(examples.begin(), examples.end(), pair), pair);
  if (static_cast<int>(examples.size()) > SelfIntersectionReport::kMaxExamples) examples.pop_back();
}

std::vector<Vec3> to_double(const Eigen::Ref<const RowMatrixXf>& vertices) {
  std::vector<Vec3> points(static_cast<std::size_t>(vertices.rows()));
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    points[v] = vertices.row(v).transpose().cast<double>();
  return points;
}

}  // namespace

bool triangles_intersect(const Vec3& p1, const Vec3& q1, const Vec3& r1, const Vec3& p2,
                         const Vec3& q2, const Vec3& r2) {
  // 1. T1's corners against π2; all strictly on one side → apart. Corners within
  //    kCoplanarTolerance·(longest edge) of the plane count as on it (see plane_distances).
  const std::array<Vec3, 3> t1{p1, q1, r1}, t2{p2, q2, r2};
  const double scale = longest_edge(t1, t2);
  const Vec3 n1 = (q1 - p1).cross(r1 - p1), n2 = (q2 - p2).cross(r2 - p2);
  const std::array<double, 3> d1 = plane_distances(p2, n2, t1, scale);
  const double dp1 = d1[0], dq1 = d1[1], dr1 = d1[2];
  if (dp1 * dq1 > 0 && dp1 * dr1 > 0) return false;
  // 2. T2's corners against π1.
  const std::array<double, 3> d2 = plane_distances(p1, n1, t2, scale);
  const double dp2 = d2[0], dq2 = d2[1], dr2 = d2[2];
  if (dp2 * dq2 > 0 && dp2 * dr2 > 0) return false;
  // 3. Put T1's lone vertex first; when it lies on the negative side of π2, swap q2 and r2 so that
  //    it is positive (a corner on the plane counts with whichever side makes it lone). The
  //    orientations of T2 against π1 are permuted along with T2's corners.
  const auto next = [&](const Vec3& a, const Vec3& b, const Vec3& c, bool swap) {
    return swap ? intersect_with_t2_canonical(a, b, c, p2, r2, q2, dp2, dr2, dq2, t1, t2, n1)
                : intersect_with_t2_canonical(a, b, c, p2, q2, r2, dp2, dq2, dr2, t1, t2, n1);
  };
  if (dp1 > 0) {
    if (dq1 > 0) return next(r1, p1, q1, true);
    if (dr1 > 0) return next(q1, r1, p1, true);
    return next(p1, q1, r1, false);
  }
  if (dp1 < 0) {
    if (dq1 < 0) return next(r1, p1, q1, false);
    if (dr1 < 0) return next(q1, r1, p1, false);
    return next(p1, q1, r1, true);
  }
  if (dq1 < 0) {
    if (dr1 >= 0) return next(q1, r1, p1, true);
    return next(p1, q1, r1, false);
  }
  if (dq1 > 0) {
    if (dr1 > 0) return next(p1, q1, r1, true);
    return next(q1, r1, p1, false);
  }
  if (dr1 > 0) return next(r1, p1, q1, false);
  if (dr1 < 0) return next(r1, p1, q1, true);
  // 4. All of T1 lies in π2: coplanar.
  return coplanar_triangles_intersect(t1, t2, n1);
}

SelfIntersectionReport find_self_intersections(
    const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
    std::span<const int> face_part, const std::function<bool(int, int)>& parts_may_touch) {
  // 1. Input.
  check_mesh_arrays(vertices, faces, "find_self_intersections");
  if (!face_part.empty() && static_cast<Eigen::Index>(face_part.size()) != faces.rows())
    fail("find_self_intersections: face_part", "expected " + std::to_string(faces.rows()) +
                                                   " labels (one per face) or none, got " +
                                                   std::to_string(face_part.size()));
  SelfIntersectionReport report;
  // 2. Corners in double, the faces with a plane, their boxes and the mean edge length.
  const std::vector<Vec3> points = to_double(vertices);
  const auto face_corner = [&](int f, int k) -> const Vec3& { return points[faces(f, k)]; };
  std::vector<Box> boxes(static_cast<std::size_t>(faces.rows()));
  std::vector<int> active;
  double edge_sum = 0.0;
  for (int f = 0; f < static_cast<int>(faces.rows()); ++f) {
    const Vec3 &a = face_corner(f, 0), &b = face_corner(f, 1), &c = face_corner(f, 2);
    if ((b - a).cross(c - a) == Vec3::Zero()) continue;
    active.push_back(f);
    boxes[f] = Box{a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)};
    edge_sum += (b - a).norm() + (c - b).norm() + (a - c).norm();
  }
  if (active.size() < 2) return report;
  const double mean_edge = edge_sum / (3.0 * static_cast<double>(active.size()));
  // 3. The grid.
  const FaceGrid grid = build_grid(boxes, active, mean_edge);
  // 4. Pairs within each cell.
  for (std::int64_t z = 0; z < grid.dims[2]; ++z)
    for (std::int64_t y = 0; y < grid.dims[1]; ++y)
      for (std::int64_t x = 0; x < grid.dims[0]; ++x) {
        const std::int64_t c = grid.index(x, y, z);
        for (std::int64_t i = grid.start[c]; i < grid.start[c + 1]; ++i)
          for (std::int64_t j = i + 1; j < grid.start[c + 1]; ++j) {
            const int a = grid.entries[i], b = grid.entries[j];  // a < b
            if (!face_part.empty() && face_part[a] == face_part[b]) continue;
            if (!boxes_overlap(boxes[a], boxes[b])) continue;
            if (parts_may_touch && !face_part.empty() &&
                parts_may_touch(std::min(face_part[a], face_part[b]),
                                std::max(face_part[a], face_part[b])))
              continue;
            // Test each pair only in the cell holding its boxes' overlap's lowest corner.
            const auto &la = grid.lo_cell[a], &lb = grid.lo_cell[b];
            if (std::max(la[0], lb[0]) != x || std::max(la[1], lb[1]) != y ||
                std::max(la[2], lb[2]) != z)
              continue;
            if (share_a_vertex(faces, a, b)) continue;
            if (triangles_intersect(face_corner(a, 0), face_corner(a, 1), face_corner(a, 2),
                                    face_corner(b, 0), face_corner(b, 1), face_corner(b, 2)))
              record(report, {a, b});
          }
      }
  return report;
}

double winding_number(const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
                      const Eigen::Vector3d& point) {
  check_mesh_arrays(vertices, faces, "winding_number");
  // Ω = 2 atan2(a·(b×c), |a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|), a, b, c the corners relative
  // to the point (van Oosterom & Strackee 1983). A corner at the point gives atan2(0, 0) = 0.
  double solid_angle = 0.0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Vec3 a = vertices.row(faces(f, 0)).transpose().cast<double>() - point;
    const Vec3 b = vertices.row(faces(f, 1)).transpose().cast<double>() - point;
    const Vec3 c = vertices.row(faces(f, 2)).transpose().cast<double>() - point;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    solid_angle += 2.0 * std::atan2(numerator, denominator);
  }
  return solid_angle / (4.0 * std::numbers::pi);
}

bool point_inside(const Eigen::Ref<const RowMatrixXf>& vertices, const FaceMatrix& faces,
                  const Eigen::Vector3d& point) {
  return std::abs(winding_number(vertices, faces, point)) >= 0.5;
}

}  // namespace smplsynth::body
