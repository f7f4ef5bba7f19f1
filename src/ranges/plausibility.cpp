#include "smplsynth/ranges/plausibility.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/self_intersection.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/ranges/sampler.hpp"

namespace smplsynth::ranges {
namespace {

constexpr int kChunk = 32;  // poses per forward call

// Per face, the body part (joint) it belongs to; see check_plausibility.
std::vector<int> face_parts(const body::Model& model) {
  const body::ModelArrays& arrays = model.arrays();
  const Eigen::Index V = arrays.weights.rows();
  // 1. Per vertex, the joint of its largest weight (the lowest joint index among equals).
  std::vector<int> vertex_part(static_cast<std::size_t>(V), 0);
  for (Eigen::Index v = 0; v < V; ++v) {
    float best = -std::numeric_limits<float>::infinity();
    for (SparseRowMatrixXf::InnerIterator it(arrays.weights, v); it; ++it)
      if (it.value() > best || (it.value() == best && it.col() < vertex_part[v])) {
        best = it.value();
        vertex_part[v] = static_cast<int>(it.col());
      }
  }
  // 2. Per face, the majority of its corners; else the joint with the largest summed weight.
  std::vector<int> parts(static_cast<std::size_t>(arrays.faces.rows()));
  for (Eigen::Index f = 0; f < arrays.faces.rows(); ++f) {
    const int a = vertex_part[arrays.faces(f, 0)], b = vertex_part[arrays.faces(f, 1)],
              c = vertex_part[arrays.faces(f, 2)];
    if (a == b || a == c) {
      parts[f] = a;
    } else if (b == c) {
      parts[f] = b;
    } else {
      int best = a;
      double best_sum = -1.0;
      for (const int joint : {a, b, c}) {
        double sum = 0.0;
        for (int k = 0; k < 3; ++k)
          sum += arrays.weights.coeff(arrays.faces(f, k), joint);
        if (sum > best_sum) {
          best_sum = sum;
          best = joint;
        }
      }
      parts[f] = best;
    }
  }
  return parts;
}

}  // namespace

PartIntersectionTest::PartIntersectionTest(const body::Model& model)
    : parts_(face_parts(model)), parents_(model.arrays().parents), faces_(model.arrays().faces) {}

bool PartIntersectionTest::intersects(const Eigen::Ref<const RowMatrixXf>& vertices) const {
  const auto adjacent = [this](int a, int b) { return parents_[b] == a || parents_[a] == b; };
  return body::find_self_intersections(vertices, faces_, parts_, adjacent).intersecting_pairs > 0;
}

PlausibilityReport check_plausibility(const RangeTable& file_table, const body::Model& model,
                                      int samples, std::uint64_t seed) {
  if (samples < 1)
    fail("samples", "expected at least 1, got " + std::to_string(samples));
  // 1. The table for the model's joints, and the parts' intersection test.
  ResolvedTable resolved = resolve_table(file_table, model.arrays().joint_names, model.source());
  const RangeTable& table = resolved.table;
  const int J = table.joint_count();
  const PartIntersectionTest intersection_test(model);

  // 2. The poses.
  const Sampler sampler(table);
  RowMatrixXf poses(samples, 3 * J);
  for (int k = 0; k < samples; ++k)
    sampler.pose(seed, 0, static_cast<std::uint64_t>(k),
                 std::span<float>(poses.row(k).data(), 3 * std::size_t(J)));

  PlausibilityReport report;
  report.samples = samples;
  report.joints = table.joints;
  report.dropped = std::move(resolved.dropped);
  report.low.resize(J);
  report.high.resize(J);
  for (int j = 0; j < J; ++j)
    for (int a = 0; a < 3; ++a) {
      const auto column = poses.col(3 * j + a);
      report.low[j][a] = column.minCoeff();
      report.high[j][a] = column.maxCoeff();
    }

  // 3. Pose, then measure each body (in parallel: each pose's results go to its own slot).
  std::vector<double> lowest(static_cast<std::size_t>(samples));
  std::vector<char> intersecting(static_cast<std::size_t>(samples), 0);
  body::ForwardPass pass(model);
  body::BodyBatch batch;
  const RowMatrixXf betas = RowMatrixXf::Zero(kChunk, 1);
  const int V = model.vertex_count();
  for (int first = 0; first < samples; first += kChunk) {
    const int count = std::min(kChunk, samples - first);
    pass.run(betas.topRows(count), poses.middleRows(first, count), RowMatrixXf(0, 3), batch);
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < count; ++i) {
      const Eigen::Map<const RowMatrixXf> vertices(batch.vertices.row(i).data(), V, 3);
      const float pelvis_y = batch.joints(i, 1);
      lowest[first + i] = static_cast<double>(vertices.col(1).minCoeff()) - pelvis_y;
      intersecting[first + i] = intersection_test.intersects(vertices) ? 1 : 0;
    }
  }

  // 4. Summaries, in sample order.
  double sum = 0.0;
  report.lowest_min = report.lowest_max = lowest[0];
  for (int k = 0; k < samples; ++k) {
    sum += lowest[k];
    report.lowest_min = std::min(report.lowest_min, lowest[k]);
    report.lowest_max = std::max(report.lowest_max, lowest[k]);
    if (intersecting[k]) {
      ++report.self_intersecting;
      if (static_cast<int>(report.intersecting_examples.size()) < PlausibilityReport::kMaxExamples)
        report.intersecting_examples.push_back(k);
    }
  }
  report.lowest_mean = sum / samples;
  return report;
}

std::string format_report(const PlausibilityReport& report) {
  constexpr double kDegrees = 180.0 / std::numbers::pi;
  std::string text;
  char line[160];
  std::snprintf(line, sizeof line, "plausibility over %d sampled poses (betas 0):\n",
                report.samples);
  text += line;
  std::snprintf(line, sizeof line, "  self-intersecting:  %d of %d (%.1f%%)",
                report.self_intersecting, report.samples,
                100.0 * report.self_intersecting / std::max(1, report.samples));
  text += line;
  if (!report.intersecting_examples.empty()) {
    text += ", e.g. poses";
    for (const int k : report.intersecting_examples)
      text.append(" ").append(std::to_string(k));
  }
  text += "\n";
  std::snprintf(line, sizeof line,
                "  lowest vertex y:    mean %.3f m, min %.3f m, max %.3f m (pelvis at 0)\n",
                report.lowest_mean, report.lowest_min, report.lowest_max);
  text += line;
  text += "  sampled extremes (axis-angle, degrees: x / y / z):\n";
  const std::vector<std::string>& names = report.joints;
  for (std::size_t j = 0; j < names.size(); ++j) {
    bool moves = false;
    for (int a = 0; a < 3; ++a)
      moves = moves || report.low[j][a] != report.high[j][a] || report.low[j][a] != 0.0;
    if (!moves) continue;
    std::snprintf(line, sizeof line, "    %-15s [%7.2f, %7.2f]  [%7.2f, %7.2f]  [%7.2f, %7.2f]\n",
                  names[j].c_str(), report.low[j][0] * kDegrees, report.high[j][0] * kDegrees,
                  report.low[j][1] * kDegrees, report.high[j][1] * kDegrees,
                  report.low[j][2] * kDegrees, report.high[j][2] * kDegrees);
    text += line;
  }
  return text;
}

}  // namespace smplsynth::ranges
