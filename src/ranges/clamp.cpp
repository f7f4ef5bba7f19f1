#include "smplsynth/ranges/clamp.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

#include "smplsynth/body/rotation.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/ranges/sampler.hpp"

namespace smplsynth::ranges {
namespace {

constexpr double kPi = std::numbers::pi;

// How far x lies outside [lo, hi] (0 inside).
double outside(double x, const Bound& bound) {
  return x < bound.lo ? bound.lo - x : (x > bound.hi ? x - bound.hi : 0.0);
}

// x + 2πn for the n ∈ {−1, 0, 1} that brings it nearest the bound (ties: the smallest |n|).
double nearest_turn(double x, const Bound& bound) {
  double best = x;
  for (const double shifted : {x - 2.0 * kPi, x + 2.0 * kPi})
    if (outside(shifted, bound) < outside(best, bound)) best = shifted;
  return best;
}

double wrap_pi(double x) {
  while (x > kPi)
    x -= 2.0 * kPi;
  while (x <= -kPi)
    x += 2.0 * kPi;
  return x;
}

// The Euler triple of `rotation` nearest the joint's box: of (a, b, c) and its twin
// (a + π, π − b, c + π), each angle shifted by a turn towards its bound, the one least outside.
// At gimbal lock c is chosen first (its bound's value nearest 0) and a follows from a ± c.
Eigen::Vector3d nearest_euler(const Eigen::Matrix3d& rotation, const std::array<Bound, 3>& bounds) {
  const Eigen::Vector3d e = rotation_to_euler_xyz(rotation);
  if (std::abs(std::cos(e[1])) < 1e-9) {
    // R = Rx(a)·Ry(±π/2)·Rz(c) depends on a + c (b = +π/2) or a − c (b = −π/2) only.
    const double c = std::clamp(0.0, bounds[2].lo, bounds[2].hi);
    const double a = e[1] > 0 ? e[0] + e[2] - c : e[0] - e[2] + c;
    return {nearest_turn(wrap_pi(a), bounds[0]), e[1], c};
  }
  const std::array<Eigen::Vector3d, 2> twins = {
      e, Eigen::Vector3d(wrap_pi(e[0] + kPi), wrap_pi(kPi - e[1]), wrap_pi(e[2] + kPi))};
  Eigen::Vector3d best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& twin : twins) {
    Eigen::Vector3d shifted;
    double distance = 0.0;
    for (int a = 0; a < 3; ++a) {
      shifted[a] = nearest_turn(twin[a], bounds[a]);
      distance += outside(shifted[a], bounds[a]) * outside(shifted[a], bounds[a]);
    }
    if (distance < best_distance) {
      best = shifted;
      best_distance = distance;
    }
  }
  return best;
}

float clamp_to(float x, const Bound& bound) {
  const FloatInterval interval = float_interval(bound);
  return std::clamp(x, interval.lo, interval.hi);
}

// Sets every tie's members to the clamped mean of their values (double accumulation; a tie whose
// members are equal and in range keeps its value exactly).
template <typename Value>
void apply_ties(const RangeTable& table, std::vector<Value>& values) {
  for (const Tie& tie : table.ties) {
    if (tie.members.empty()) continue;
    double sum = 0.0;
    for (const Component& m : tie.members)
      sum += static_cast<double>(values[3 * m.joint + m.axis]);
    const double mean = sum / static_cast<double>(tie.members.size());
    const Component& first = tie.members.front();
    const Bound& bound = table.bounds[first.joint][first.axis];
    Value clamped;
    if constexpr (std::is_same_v<Value, float>)
      clamped = clamp_to(static_cast<float>(mean), bound);
    else
      clamped = std::clamp(mean, bound.lo, bound.hi);
    for (const Component& m : tie.members)
      values[3 * m.joint + m.axis] = clamped;
  }
}

void clamp_axis_angle(const RangeTable& table, std::vector<float>& values) {
  apply_ties(table, values);  // first: a tie takes the clamped mean of its members' values
  for (std::size_t c = 0; c < values.size(); ++c)
    values[c] = clamp_to(values[c], table.bounds[c / 3][c % 3]);
}

void clamp_euler(const RangeTable& table, std::vector<float>& values) {
  // 1. Each joint's Euler triple nearest its box; whether it is inside (within the tolerance).
  const int J = table.joint_count();
  std::vector<double> euler(3 * std::size_t(J));
  std::vector<bool> inside(std::size_t(J), true);
  for (int j = 0; j < J; ++j) {
    const Eigen::Vector3d omega(values[3 * j], values[3 * j + 1], values[3 * j + 2]);
    const Eigen::Vector3d e = nearest_euler(body::rodrigues(omega), table.bounds[j]);
    for (int a = 0; a < 3; ++a) {
      euler[3 * j + a] = e[a];
      if (outside(e[a], table.bounds[j][a]) > kEulerTolerance) inside[j] = false;
    }
  }
  // 2. Ties: a tie whose members are all inside and agree (within the tolerance) is left alone;
  //    otherwise its members' joints are redone.
  for (const Tie& tie : table.ties) {
    if (tie.members.empty()) continue;
    double lo = INFINITY, hi = -INFINITY;
    bool all_inside = true;
    for (const Component& m : tie.members) {
      lo = std::min(lo, euler[3 * m.joint + m.axis]);
      hi = std::max(hi, euler[3 * m.joint + m.axis]);
      all_inside = all_inside && inside[m.joint];
    }
    if (all_inside && hi - lo <= kEulerTolerance) continue;
    for (const Component& m : tie.members)
      inside[m.joint] = false;
  }
  // 3. Clamp the angles of the joints outside, set the ties, convert those joints back.
  for (int c = 0; c < 3 * J; ++c)
    if (!inside[c / 3])
      euler[c] = std::clamp(euler[c], table.bounds[c / 3][c % 3].lo, table.bounds[c / 3][c % 3].hi);
  apply_ties(table, euler);
  for (int j = 0; j < J; ++j) {
    if (inside[j]) continue;
    const Eigen::Vector3d omega =
        euler_xyz_to_axis_angle({euler[3 * j], euler[3 * j + 1], euler[3 * j + 2]});
    for (int a = 0; a < 3; ++a)
      values[3 * j + a] = static_cast<float>(omega[a]) + 0.0f;  // no −0
  }
}

}  // namespace

FloatInterval float_interval(const Bound& bound) {
  float lo = static_cast<float>(bound.lo);
  if (static_cast<double>(lo) < bound.lo) lo = std::nextafter(lo, INFINITY);
  float hi = static_cast<float>(bound.hi);
  if (static_cast<double>(hi) > bound.hi) hi = std::nextafter(hi, -INFINITY);
  if (lo > hi) lo = hi = static_cast<float>(0.5 * bound.lo + 0.5 * bound.hi);
  return {lo, hi};
}

Eigen::Matrix3d euler_xyz_to_rotation(const Eigen::Vector3d& euler) {
  return (Eigen::AngleAxisd(euler[0], Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(euler[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(euler[2], Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Vector3d rotation_to_euler_xyz(const Eigen::Matrix3d& r) {
  // R = Rx(a)·Ry(b)·Rz(c) =
  //   [ cb·cc            −cb·sc             sb    ]
  //   [ ca·sc + sa·sb·cc  ca·cc − sa·sb·sc  −sa·cb ]
  //   [ sa·sc − ca·sb·cc  sa·cc + ca·sb·sc   ca·cb ]
  const double cb = std::hypot(r(0, 0), r(0, 1));
  const double b = std::atan2(r(0, 2), cb);
  if (std::abs(std::cos(b)) < 1e-9) {
    // Gimbal lock: row 1 is (sin(a + c), cos(a + c), 0) at b = π/2 and (sin(c − a), cos(c − a), 0)
    // at b = −π/2; take c = 0.
    const double angle = std::atan2(r(1, 0), r(1, 1));
    return {b > 0 ? angle : -angle, b, 0.0};
  }
  return {std::atan2(-r(1, 2), r(2, 2)), b, std::atan2(-r(0, 1), r(0, 0))};
}

void clamp_pose(const RangeTable& table, std::span<float> pose, ClampStats& stats) {
  SMPLSYNTH_CHECK(static_cast<int>(pose.size()) == 3 * table.joint_count());
  std::vector<float> values(pose.begin(), pose.end());
  if (table.representation == Representation::kAxisAngle)
    clamp_axis_angle(table, values);
  else
    clamp_euler(table, values);
  // Stats, and the result.
  std::int64_t changed = 0;
  double sum = stats.mean_change * static_cast<double>(stats.components_changed);
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (values[c] == pose[c] || (std::isnan(values[c]) && std::isnan(pose[c]))) continue;
    const double change = std::abs(static_cast<double>(values[c]) - pose[c]);
    ++changed;
    sum += std::isfinite(change) ? change : 0.0;
    if (std::isfinite(change)) stats.max_change = std::max(stats.max_change, change);
    pose[c] = values[c];
  }
  ++stats.poses;
  if (changed > 0) ++stats.poses_changed;
  stats.components_changed += changed;
  if (stats.components_changed > 0)
    stats.mean_change = sum / static_cast<double>(stats.components_changed);
}

}  // namespace smplsynth::ranges
