#include "smplsynth/ranges/table.hpp"

#include <algorithm>

#include "smplsynth/body/family.hpp"
#include "smplsynth/body/model.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/suggest.hpp"

namespace smplsynth::ranges {
namespace {

constexpr std::string_view kAxisNames[3] = {"x", "y", "z"};

bool is_family_joint(std::string_view name) {
  const auto names = body::family_joint_names();
  return std::ranges::find(names, name) != names.end();
}

}  // namespace

std::vector<std::string> RangeTable::default_joints() {
  const auto names = body::smpl_joint_names();
  return {names.begin(), names.end()};
}

int RangeTable::joint_index(std::string_view name) const {
  const auto it = std::ranges::find(joints, name);
  return it == joints.end() ? -1 : static_cast<int>(it - joints.begin());
}

int RangeTable::add_joint(std::string name) {
  joints.push_back(std::move(name));
  bounds.emplace_back();
  file_bounds.emplace_back();
  listed.push_back(false);
  return joint_count() - 1;
}

std::string RangeTable::component_name(Component c) const {
  return joints[c.joint] + "." + std::string(kAxisNames[c.axis]);
}

ResolvedTable resolve_table(const RangeTable& table, std::span<const std::string> model_joints,
                            std::string_view model_source) {
  ResolvedTable resolved{table, {}};
  RangeTable& out = resolved.table;
  out.joints.assign(model_joints.begin(), model_joints.end());
  const std::size_t J = model_joints.size();
  out.bounds.assign(J, {});
  out.file_bounds.assign(J, {});
  out.listed.assign(J, false);
  // 1. Each joint of the table to the model's joint of that name.
  std::vector<int> to_model(table.joints.size(), -1);
  bool any = false, bounds_some = false;  // the table lists a joint of the model; any joint
  for (int t = 0; t < table.joint_count(); ++t) {
    const int m = out.joint_index(table.joints[t]);
    to_model[t] = m;
    if (!table.listed[t]) continue;
    bounds_some = true;
    if (m < 0) {
      if (!is_family_joint(table.joints[t]))
        fail(table.source.string(),
             "joint '" + table.joints[t] + "' is not a joint of " + std::string(model_source) +
                 (did_you_mean(table.joints[t], model_joints).empty()
                      ? ""
                      : "; " + did_you_mean(table.joints[t], model_joints)));
      resolved.dropped.push_back(table.joints[t]);
      continue;
    }
    any = true;
    out.bounds[m] = table.bounds[t];
    out.file_bounds[m] = table.file_bounds[t];
    out.listed[m] = true;
  }
  // A table for another tree can share a few names with this one (SMAL's spine1 is not SMPL's):
  // keeping fewer joints than it leaves out means it was written for another skeleton.
  const std::size_t kept = static_cast<std::size_t>(
      std::count(out.listed.begin(), out.listed.end(), true));
  if (bounds_some && kept < resolved.dropped.size() + (any ? 0 : 1))
    fail(table.source.string(),
         "bounds " + std::to_string(kept) + " of the joints of " + std::string(model_source) +
             " and " + std::to_string(resolved.dropped.size()) +
             " it does not have: it is written for another skeleton");
  // 2. Ties, on the members the model has; a tie left with fewer than 2 members draws for one
  //    component only, which its bound alone already does.
  out.ties.clear();
  for (const Tie& tie : table.ties) {
    Tie kept{tie.name, {}};
    for (const Component& c : tie.members)
      if (to_model[c.joint] >= 0) kept.members.push_back({to_model[c.joint], c.axis});
    if (kept.members.size() >= 2) out.ties.push_back(std::move(kept));
  }
  return resolved;
}

RangeTable join_tables(std::span<const RangeTable> tables) {
  SMPLSYNTH_CHECK(!tables.empty());
  RangeTable joined = tables.front();
  const auto name_of = [](const RangeTable& t) { return t.source.string(); };
  for (const RangeTable& other : tables.subspan(1)) {
    const std::string both = name_of(joined) + " + " + name_of(other);
    if (other.units != joined.units || other.representation != joined.representation)
      fail(both, "tables joined with '+' must have the same units and representation; got " +
                     std::string(to_string(joined.representation)) + " in " +
                     std::string(to_string(joined.units)) + " and " +
                     std::string(to_string(other.representation)) + " in " +
                     std::string(to_string(other.units)));
    std::vector<int> to_joined(other.joints.size());
    for (int t = 0; t < other.joint_count(); ++t) {
      int j = joined.joint_index(other.joints[t]);
      if (j < 0) j = joined.add_joint(other.joints[t]);
      to_joined[t] = j;
      if (!other.listed[t]) continue;
      if (joined.listed[j])
        fail(both, "both tables list joint '" + other.joints[t] + "'; a joint may come from one");
      joined.bounds[j] = other.bounds[t];
      joined.file_bounds[j] = other.file_bounds[t];
      joined.listed[j] = true;
    }
    for (const Tie& tie : other.ties) {
      for (const Tie& mine : joined.ties)
        if (mine.name == tie.name) fail(both, "both tables have a tie named '" + tie.name + "'");
      Tie moved{tie.name, {}};
      for (const Component& c : tie.members) moved.members.push_back({to_joined[c.joint], c.axis});
      joined.ties.push_back(std::move(moved));
    }
  }
  return joined;
}

}  // namespace smplsynth::ranges
