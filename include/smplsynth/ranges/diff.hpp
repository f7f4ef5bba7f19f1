// Differences between two pose-range tables: per joint and axis, ties, betas
// (`smplsynth ranges diff A B`).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/ranges/table.hpp"

namespace smplsynth::ranges {

// One component whose bound differs (radians; compared to 1e-9 rad, so a degree table and its
// radian twin are equal).
struct BoundChange {
  Component component;
  Bound a, b;
};

// A tie present in one table only. Ties are compared by their member sets: the same members
// under another name are the same tie.
struct TieChange {
  enum class Side { kOnlyInA, kOnlyInB };
  Side side;
  Tie tie;    // members index TableDiff::joints
  Bound draw;  // the bound its one draw comes from, radians
};

// A scalar setting that differs: "representation", "betas.count", "betas.distribution",
// "betas.range", "betas.mean", "betas.std", "betas.clamp". Values as text.
struct FieldChange {
  std::string field;
  std::string a, b;
};

struct TableDiff {
  std::vector<std::string> joints;  // the joints components index: a's, then those only b names
  std::vector<FieldChange> fields;
  std::vector<BoundChange> bounds;  // joint-major, x/y/z order
  std::vector<TieChange> ties;      // a's ties first, in file order
  bool empty() const { return fields.empty() && bounds.empty() && ties.empty(); }
  std::size_t size() const { return fields.size() + bounds.size() + ties.size(); }
  std::string component_name(Component c) const;  // "left_elbow.x"
};

// What changes from `a` to `b`. Names, descriptions and file units are not compared (bounds are
// compared in radians); a joint listed in one table and not in the other differs only if its
// bounds do (an unlisted joint is fixed at 0).
TableDiff diff_tables(const RangeTable& a, const RangeTable& b);

// The differences as lines, bounds in degrees:
//   --- a (name)
//   +++ b (name)
//   left_foot.x       [-1, 1] -> 0
//   tie + spine: spine1.x spine1.y ...
//   betas.count       10 -> 16
//   3 differences
std::string format_diff(const TableDiff& diff, const RangeTable& a, const RangeTable& b);

// A bound in degrees as tables print it: "0", "[-90, 0]" (6 significant digits).
std::string format_degrees(Bound bound);

}  // namespace smplsynth::ranges
