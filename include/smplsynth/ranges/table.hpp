// Pose-range tables: per-joint bounds on an SMPL-family model's pose parameters, ties between
// components that share one random draw, and the distribution of the shape parameters (betas).
// The file format (TOML) is documented in docs/ranges.md; the shipped tables are in ranges/.
// Joints are named: a table read from a file is resolved for a model's joints before use.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::ranges {

enum class Units { kDegrees, kRadians };
inline constexpr std::array<NamedValue<Units>, 2> kUnitsNames{
    {{Units::kDegrees, "degrees"}, {Units::kRadians, "radians"}}};
inline std::string_view to_string(Units units) { return name_of(kUnitsNames, units); }

// What the bounds constrain: the 3 components of each joint's axis-angle vector (as the NPT
// generator samples), or the intrinsic XYZ Euler angles of its local rotation.
enum class Representation { kAxisAngle, kEulerXyz };
inline constexpr std::array<NamedValue<Representation>, 2> kRepresentationNames{
    {{Representation::kAxisAngle, "axis-angle"}, {Representation::kEulerXyz, "euler-xyz"}}};
inline std::string_view to_string(Representation representation) {
  return name_of(kRepresentationNames, representation);
}

// One component's closed interval, in radians. lo == hi is a fixed value.
struct Bound {
  double lo = 0.0;
  double hi = 0.0;
  bool fixed() const { return lo == hi; }
};

// A pose component: joint j (an index into RangeTable::joints) and axis a (0 = x, 1 = y, 2 = z).
struct Component {
  int joint = 0;
  int axis = 0;
  bool operator==(const Component&) const = default;
};

// Components that share one draw: every member takes the same value, drawn uniformly from the
// bound they all share (members with different bounds, or fixed ones, are validation errors).
struct Tie {
  std::string name;
  std::vector<Component> members;
};

struct BetaDistribution {
  enum class Kind { kUniform, kNormal };
  static constexpr std::array<NamedValue<Kind>, 2> kKindNames{
      {{Kind::kUniform, "uniform"}, {Kind::kNormal, "normal"}}};
  int count = 10;  // K: betas drawn per identity
  Kind kind = Kind::kUniform;
  double lo = -4.0, hi = 4.0;       // uniform: [lo, hi)
  double mean = 0.0, stddev = 1.0;  // normal
  std::optional<Bound> clamp;       // applied after drawing, when given
};

struct RangeTable {
  std::string name;
  std::string description;
  Units units = Units::kDegrees;  // of the file; bounds below are always radians
  Representation representation = Representation::kAxisAngle;
  // The joints the arrays below are indexed by (J_t), root first. As read from a file: SMPL's 24
  // joints, then the other SMPL-family joints (family.hpp) the file names, in file order. Resolved
  // for a model (resolve_table): that model's joints, in its order.
  std::vector<std::string> joints = default_joints();
  // Per joint and axis, radians. Joints not listed in the file are fixed at 0 (listed = false).
  std::vector<std::array<Bound, 3>> bounds = std::vector<std::array<Bound, 3>>(joints.size());
  // The same bounds as the file writes them, in `units`: a generator that converts its own draws
  // (the NPT authors' math.radians(random.uniform(lo, hi))) needs the numbers before conversion.
  std::vector<std::array<Bound, 3>> file_bounds = bounds;
  std::vector<bool> listed = std::vector<bool>(joints.size(), false);
  std::vector<Tie> ties;
  BetaDistribution betas;
  std::filesystem::path source;  // the file it came from
  std::string text;              // the file's TOML text, verbatim (recorded in dataset shards)

  int joint_count() const { return static_cast<int>(joints.size()); }
  // The index of joint `name` in `joints`, or −1.
  int joint_index(std::string_view name) const;
  // Appends a joint, unlisted (fixed at 0); returns its index.
  int add_joint(std::string name);
  // "left_elbow.x"
  std::string component_name(Component c) const;

  static std::vector<std::string> default_joints();  // SMPL's 24
};

// A table made for the joints of `model_joints` (a model's joint names, root first): every joint
// of the model gets the table's bounds for that name, or is fixed at 0 when the table does not
// list it; ties follow their members. A listed joint of the table that the model lacks is an
// error naming it and the model (`model_source`), with a suggestion, unless it is a joint of
// another SMPL-family tree (SMPL's left_hand on an SMPL+H model): those are left out and named in
// `dropped`. A table that keeps fewer of its joints than it leaves out (or none) is an error: it
// was written for another skeleton.
struct ResolvedTable {
  RangeTable table;
  std::vector<std::string> dropped;  // listed joints the model does not have, in table order
};
ResolvedTable resolve_table(const RangeTable& table, std::span<const std::string> model_joints,
                            std::string_view model_source);

// Tables joined into one ("npt-code+hands": a body table and a hand table): the joints of each,
// the ties of each, the betas, name and source of the first. They must agree on units and
// representation, and no joint may be listed (nor tie name used) by two of them; errors name both
// tables. `text` is the first table's.
RangeTable join_tables(std::span<const RangeTable> tables);

}  // namespace smplsynth::ranges
