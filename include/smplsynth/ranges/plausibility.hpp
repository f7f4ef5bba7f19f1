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
  std::vector<std::string> joints;   // J: the model's joints
  std::vector<std::string> dropped;  // joints the table bounds that the model lacks
  // Per joint and axis, the smallest and largest sampled axis-angle component, radians (J×3).
  std::vector<std::array<double, 3>> low, high;
  // The lowest vertex of each posed body (y, metres, pelvis at the origin): mean, min, max.
  double lowest_mean = 0, lowest_min = 0, lowest_max = 0;
  // Up to kMaxExamples sample indices k of self-intersecting poses, increasing.
  std::vector<int> intersecting_examples;
  static constexpr int kMaxExamples = 8;
};

// Samples `samples` poses with Sampler(resolved table).pose(seed, 0, k), k = 0..samples−1, poses `model`
// at betas 0 (its mean shape: the report is about the table's poses, not its shapes) with no
// translation, and measures them:
//  * self-intersection between non-adjacent body parts: each face belongs to the joint that most
//    of its corners are weighted to most strongly (argmax of the skinning weights; when all three
//    differ, the joint with the largest summed weight); a pose counts when two faces of different
//    parts that are not parent and child in the model's kinematic tree intersect
//    (body::find_self_intersections with face labels and a parent/child filter);
//  * per joint and axis, the sampled extremes; the lowest vertex y relative to the posed pelvis.
// Parallel over poses (OpenMP); the report does not depend on the thread count.
// The table is resolved for the model's joints first (resolve_table: its errors, and `dropped`).
// Throws Error when samples < 1.
PlausibilityReport check_plausibility(const RangeTable& table, const body::Model& model,
                                      int samples, std::uint64_t seed);

// The report as the lines `ranges validate` prints: self-intersections, lowest vertex, and the
// sampled extremes (degrees) of the joints that move.
std::string format_report(const PlausibilityReport& report);

// The self-intersection test above for one posed mesh of a model: faces labelled by body part,
// parts that are parent and child in the kinematic tree allowed to touch. Thread-safe.
class PartIntersectionTest {
 public:
  explicit PartIntersectionTest(const body::Model& model);
  // vertices: V×3, metres, the model's posed mesh.
  bool intersects(const Eigen::Ref<const RowMatrixXf>& vertices) const;

 private:
  std::vector<int> parts_;    // F: each face's joint
  std::vector<int> parents_;  // J
  FaceMatrix faces_;          // F×3
};

}  // namespace smplsynth::ranges
