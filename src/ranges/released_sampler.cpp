#include "smplsynth/ranges/released_sampler.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/mersenne_twister.hpp"

namespace smplsynth::ranges {
namespace {

bool assigned_by_the_authors(int joint) {
  return std::find(kReleasedJointOrder.begin(), kReleasedJointOrder.end(), joint) !=
         kReleasedJointOrder.end();
}

void check_drawable(const RangeTable& table) {
  const std::string where = table.name.empty() ? table.source.string() : table.name;
  if (table.units != Units::kDegrees || table.representation != Representation::kAxisAngle)
    fail(where,
         "the NPT authors' generator draws axis-angle components in degrees; this table is " +
             std::string(to_string(table.representation)) + " in " +
             std::string(to_string(table.units)));
  if (!std::ranges::equal(table.joints, body::smpl_joint_names()))
    fail(where, "the NPT authors' generator draws SMPL's 24 joints; this table also bounds " +
                    table.joints[body::kSmplJointCount]);
  for (int j = 0; j < body::kSmplJointCount; ++j) {
    if (assigned_by_the_authors(j)) continue;
    for (int a = 0; a < 3; ++a)
      if (table.file_bounds[j][a].lo != 0.0 || table.file_bounds[j][a].hi != 0.0)
        fail(where, "joint " + body::smpl_joint_names()[j] +
                        ": the NPT authors' generator never assigns it (it stays 0), so the table "
                        "must fix it at 0");
  }
  const BetaDistribution& b = table.betas;
  if (b.kind != BetaDistribution::Kind::kUniform || b.lo != -4.0 || b.hi != 4.0 || b.clamp)
    fail(where, "betas: the NPT authors' generator draws them uniform on [-4, 4), unclamped");
}

}  // namespace

ReleasedSampler::ReleasedSampler(RangeTable table) : table_(std::move(table)) {
  check_drawable(table_);
  tie_of_.fill(-1);
  for (std::size_t t = 0; t < table_.ties.size(); ++t)
    for (const Component& c : table_.ties[t].members)
      tie_of_[3 * c.joint + c.axis] = static_cast<int>(t);
}

void ReleasedSampler::pose(std::uint64_t pose_id,
                           std::span<double, body::kSmplPoseSize> pose) const {
  Mt19937 random = python_seeded(pose_id);
  std::vector<std::optional<double>> tie_value(table_.ties.size());
  std::fill(pose.begin(), pose.end(), 0.0);
  for (const int j : kReleasedJointOrder) {
    for (int a = 0; a < 3; ++a) {
      const Bound b = table_.file_bounds[j][a];
      const int tie = tie_of_[3 * j + a];
      double& value = pose[3 * j + a];
      if (b.fixed())
        value = python_radians(b.lo);
      else if (tie >= 0 && tie_value[tie])
        value = *tie_value[tie];
      else
        value = python_radians(python_uniform(random, b.lo, b.hi));
      if (tie >= 0) tie_value[tie] = value;
    }
  }
}

void ReleasedSampler::betas(std::uint64_t identity, std::span<double> betas) const {
  if (betas.size() != static_cast<std::size_t>(table_.betas.count))
    fail(table_.name, "betas: expected " + std::to_string(table_.betas.count) + " values");
  if (identity > 0xffffffffULL / 10)
    fail("identity " + std::to_string(identity),
         "the NPT authors' generator seeds numpy with 10 × identity, which must be below 2^32");
  Mt19937 random = Mt19937::seeded_with(static_cast<std::uint32_t>(10 * identity));
  for (double& beta : betas)
    beta = (random.next_double() - 0.5) * 8;
}

}  // namespace smplsynth::ranges
