// What a table's poses look like on a body: `smplsynth ranges validate --model M --samples N`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/ranges/table.hpp"

namespace smplsynth::ranges {

struct PlausibilityReport {
  int samples = 0;
  int self_intersecting = 0;  // poses in which non-adjacent body parts penetrate
  // Per joint and axis, the smallest and largest sampled axis-angle component, radians.
  std::array<std::array<double, 3>, body::kSmplJointCount> low{}, high{};
  // The lowest vertex of each posed body (y, metres, pelvis at the origin): mean, min, max.
  double lowest_mean = 0, lowest_min = 0, lowest_max = 0;
  // Up to kMaxExamples sample indices k of self-intersecting poses, increasing.
  std::vector<int> intersecting_examples;
  static constexpr int kMaxExamples = 8;
};

// Samples `samples` poses with Sampler(table).pose(seed, 0, k), k = 0..samples−1, poses `model`
// at betas 0 (its mean shape: the report is about the table's poses, not its shapes) with no
// translation, and measures them:
//  * self-intersection between non-adjacent body parts: each face belongs to the joint that most
//    of its corners are weighted to most strongly (argmax of the skinning weights; when all three
//    differ, the joint with the largest summed weight); a pose counts when two faces of different
//    parts that are not parent and child in the model's kinematic tree intersect
//    (body::find_self_intersections with face labels and a parent/child filter);
//  * per joint and axis, the sampled extremes; the lowest vertex y relative to the posed pelvis.
// Parallel over poses (OpenMP); the report does not depend on the thread count.
// Throws Error when samples < 1 or the model does not have SMPL's 24 joints.
PlausibilityReport check_plausibility(const RangeTable& table, const body::Model& model,
                                      int samples, std::uint64_t seed);

// The report as the lines `ranges validate` prints: self-intersections, lowest vertex, and the
// sampled extremes (degrees) of the joints that move.
std::string format_report(const PlausibilityReport& report);

}  // namespace smplsynth::ranges
