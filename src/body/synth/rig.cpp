#include "rig.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "smplsynth/core/error.hpp"

namespace smplsynth::body::synth {
namespace {

using Vec = Eigen::Vector3d;

constexpr int kRayCount = 96;
constexpr int kTetrahedraAveraged = 8;
constexpr double kMinBarycentric = 0.02;  // a tetrahedron must hold the joint well inside
constexpr double kMidlineFade = 0.05;     // metres

// A point on the skin as a convex combination of one face's three vertices.
struct SkinPoint {
  Vec position;
  std::array<int, 3> vertex;
  Vec barycentric;
  double distance;  // from the joint, metres
};

// Directions spread evenly over the sphere (a Fibonacci lattice).
std::vector<Vec> sphere_directions(int count) {
  std::vector<Vec> directions;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / count;
    const double r = std::sqrt(1.0 - y * y);
    directions.emplace_back(r * std::cos(golden * i), y, r * std::sin(golden * i));
  }
  return directions;
}

// The nearest hit of the ray origin + t·direction (t > 0) on the skin (Möller–Trumbore 1997).
std::optional<SkinPoint> cast(const TriangleMesh& skin, const Vec& origin, const Vec& direction) {
  std::optional<SkinPoint> best;
  for (const auto& f : skin.faces) {
    const Vec& p0 = skin.vertices[f[0]];
    const Vec e1 = skin.vertices[f[1]] - p0, e2 = skin.vertices[f[2]] - p0;
    const Vec h = direction.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) continue;
    const Vec s = origin - p0;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Vec q = s.cross(e1);
    const double v = direction.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t <= 0 || (best && t >= best->distance)) continue;
    best = SkinPoint{origin + t * direction, f, Vec(1 - u - v, u, v), t};
  }
  return best;
}

// Barycentric coordinates of x in the tetrahedron (a, b, c, d), if it is not degenerate.
std::optional<Eigen::Vector4d> barycentric(const Vec& x, const Vec& a, const Vec& b, const Vec& c,
                                           const Vec& d) {
  Eigen::Matrix3d m;
  m << b - a, c - a, d - a;
  if (std::abs(m.determinant()) < 1e-12) return std::nullopt;
  const Vec bcd = m.partialPivLu().solve(x - a);
  return Eigen::Vector4d(1 - bcd.sum(), bcd.x(), bcd.y(), bcd.z());
}

// Weights over skin points that reproduce `joint`: the average of the most compact tetrahedra
// (smallest summed distance) that contain it, over the nearest `candidates` hits.
std::vector<double> enclosing_weights(const std::vector<SkinPoint>& hits, const Vec& joint,
                                      int candidates) {
  struct Tetrahedron {
    std::array<int, 4> corner;
    Eigen::Vector4d weight;
    double size;
  };
  std::vector<Tetrahedron> found;
  const int n = std::min<int>(candidates, static_cast<int>(hits.size()));
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c)
        for (int d = c + 1; d < n; ++d) {
          const auto w = barycentric(joint, hits[a].position, hits[b].position, hits[c].position,
                                     hits[d].position);
          if (!w || w->minCoeff() < kMinBarycentric) continue;
          const double size =
              hits[a].distance + hits[b].distance + hits[c].distance + hits[d].distance;
          found.push_back({{a, b, c, d}, *w, size});
        }
  std::vector<double> weights(hits.size(), 0.0);
  if (found.empty()) return weights;
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) {
    return x.size < y.size || (x.size == y.size && x.corner < y.corner);
  });
  const int used = std::min<int>(kTetrahedraAveraged, static_cast<int>(found.size()));
  for (int t = 0; t < used; ++t)
    for (int k = 0; k < 4; ++k)
      weights[found[t].corner[k]] += found[t].weight[k] / used;
  return weights;
}

// A limb's bone does not pull skin across the body's midline: left-side joints' shares fade to
// zero from kMidlineFade metres left of the midline to a little right of it (mirrored for the
// right side), and the central joints take the rest. Without this the two thighs share the
// crotch, and spreading the legs tears it open.
void midline_fade(const BodyPlan& plan, const Vec& x, std::span<double> share) {
  const int axis = plan.lateral_axis;
  double total = 0, kept = 0;
  for (std::size_t j = 0; j < share.size(); ++j) {
    total += share[j];
    const double side = plan.joints[j][axis];
    if (std::abs(side) > 1e-9) {
      const double reach = (std::copysign(1.0, side) * x[axis] + 0.2 * kMidlineFade) / kMidlineFade;
      share[j] *= std::clamp(reach, 0.0, 1.0);
    }
    kept += share[j];
  }
  if (kept > 0)
    for (double& s : share)
      s *= total / kept;
}

}  // namespace

SparseRowMatrixXf skinning_weights(const BodyPlan& plan, const TriangleMesh& skin) {
  const int V = static_cast<int>(skin.vertices.size());
  const int J = static_cast<int>(plan.joints.size());
  // share(v, j): vertex v's share of joint j, a row per vertex.
  using Shares = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto row = [J](Shares& m, int v) { return std::span<double>(m.data() + v * J, J); };
  // 1. Primitive shares summed per joint.
  Shares share = Shares::Zero(V, J);
  std::vector<double> primitive;
  for (int v = 0; v < V; ++v) {
    primitive_shares(plan, skin.vertices[v], kSkinShareWidth, primitive);
    for (std::size_t p = 0; p < primitive.size(); ++p)
      share(v, plan.primitives[p].joint) += primitive[p];
    midline_fade(plan, skin.vertices[v], row(share, v));
  }
  // 2. Diffused over the mesh to about the same geodesic reach everywhere: where the triangles are
  //    small (creases, the crotch) a vertex takes more rounds, so the weights still change over
  //    centimetres there rather than over a few short edges.
  std::vector<std::vector<int>> neighbours(V);
  for (const auto& f : skin.faces)
    for (int c = 0; c < 3; ++c)
      neighbours[f[c]].push_back(f[(c + 1) % 3]), neighbours[f[(c + 1) % 3]].push_back(f[c]);
  std::vector<double> edge(V, 0.0);
  double mean_edge = 0;
  for (int v = 0; v < V; ++v) {
    for (const int u : neighbours[v])
      edge[v] += (skin.vertices[u] - skin.vertices[v]).norm() / neighbours[v].size();
    mean_edge += edge[v] / V;
  }
  const int base = plan.weight_diffusion_rounds;
  std::vector<int> rounds(V);
  for (int v = 0; v < V; ++v)
    rounds[v] =
        std::clamp(static_cast<int>(base * std::pow(mean_edge / edge[v], 2)), base, 4 * base);
  std::vector<double> mean(J);
  for (int round = 0; round < 4 * base; ++round) {
    Shares next = share;
    for (int v = 0; v < V; ++v) {
      if (round >= rounds[v]) continue;
      std::fill(mean.begin(), mean.end(), 0.0);
      for (const int u : neighbours[v])
        for (int j = 0; j < J; ++j)
          mean[j] += share(u, j) / neighbours[v].size();
      for (int j = 0; j < J; ++j)
        next(v, j) = 0.5 * share(v, j) + 0.5 * mean[j];
    }
    share = std::move(next);
  }
  // 3. The four largest, renormalised (ties to the lower joint index).
  std::vector<Eigen::Triplet<float>> triplets;
  std::vector<int> order(J);
  for (int v = 0; v < V; ++v) {
    for (int j = 0; j < J; ++j)
      order[j] = j;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return share(v, a) > share(v, b); });
    double kept = 0;
    for (int k = 0; k < kMaxWeightsPerVertex; ++k)
      kept += share(v, order[k]);
    for (int k = 0; k < kMaxWeightsPerVertex; ++k)
      if (share(v, order[k]) > 1e-6 * kept)
        triplets.emplace_back(v, order[k], static_cast<float>(share(v, order[k]) / kept));
  }
  SparseRowMatrixXf weights(V, J);
  weights.setFromTriplets(triplets.begin(), triplets.end());
  weights.makeCompressed();
  return weights;
}

SparseRowMatrixXf joint_regressor(const BodyPlan& plan, const TriangleMesh& skin) {
  const std::vector<Vec> directions = sphere_directions(kRayCount);
  const int J = static_cast<int>(plan.joints.size());
  std::vector<Eigen::Triplet<double>> triplets;
  for (int j = 0; j < J; ++j) {
    // 1. Where rays from the joint meet the skin, nearest first.
    std::vector<SkinPoint> hits;
    for (const Vec& direction : directions)
      if (auto hit = cast(skin, plan.joints[j], direction)) hits.push_back(*hit);
    std::stable_sort(hits.begin(), hits.end(),
                     [](const auto& a, const auto& b) { return a.distance < b.distance; });
    // 2. Enclosing tetrahedra on the nearest hits, widening the search until some contain it.
    std::vector<double> weights;
    for (int candidates = 12; candidates <= kRayCount; candidates += 4) {
      weights = enclosing_weights(hits, plan.joints[j], candidates);
      if (*std::max_element(weights.begin(), weights.end()) > 0) break;
    }
    if (*std::max_element(weights.begin(), weights.end()) == 0)
      fail("body synthesis", "joint " + std::to_string(j) + " is not enclosed by the skin");
    // 3. Each hit is a convex combination of its face's vertices.
    for (std::size_t h = 0; h < hits.size(); ++h)
      if (weights[h] > 0)
        for (int k = 0; k < 3; ++k)
          triplets.emplace_back(j, hits[h].vertex[k], weights[h] * hits[h].barycentric[k]);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> regressor(J, static_cast<int>(skin.vertices.size()));
  regressor.setFromTriplets(triplets.begin(), triplets.end());  // duplicates add up
  return regressor.cast<float>();
}

RowMatrixXf shape_directions(const BodyPlan& rest, std::span<const BodyPlan> moved,
                             const TriangleMesh& skin) {
  const int V = static_cast<int>(skin.vertices.size());
  const int K = static_cast<int>(moved.size());
  RowMatrixXf directions(3 * V, K);
  for (int k = 0; k < K; ++k) {
#pragma omp parallel for schedule(static)
    for (int v = 0; v < V; ++v) {
      std::vector<double> shares;
      const Vec& x = skin.vertices[v];
      primitive_shares(rest, x, kShapeShareWidth, shares);
      Vec target = Vec::Zero();
      for (std::size_t p = 0; p < shares.size(); ++p)
        target += shares[p] * rest.primitives[p].map_to(moved[k].primitives[p], x);
      for (int c = 0; c < 3; ++c)
        directions(3 * v + c, k) = static_cast<float>(target[c] - x[c]);
    }
  }
  return directions;
}

}  // namespace smplsynth::body::synth
