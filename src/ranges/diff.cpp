#include "smplsynth/ranges/diff.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

namespace smplsynth::ranges {
namespace {

constexpr double kTolerance = 1e-9;  // radians
constexpr std::string_view kAxes[3] = {"x", "y", "z"};

std::string number(double v) {
  std::ostringstream out;
  out << std::setprecision(6) << (v == 0.0 ? 0.0 : v);  // no "-0"
  return out.str();
}

bool same(double a, double b) {
  return std::abs(a - b) <= kTolerance;
}
bool same(Bound a, Bound b) {
  return same(a.lo, b.lo) && same(a.hi, b.hi);
}

std::vector<Component> sorted_members(const Tie& tie) {
  std::vector<Component> members = tie.members;
  std::sort(members.begin(), members.end(), [](Component x, Component y) {
    return std::pair(x.joint, x.axis) < std::pair(y.joint, y.axis);
  });
  return members;
}

bool has_tie(const std::vector<Tie>& ties, const Tie& tie) {
  const std::vector<Component> members = sorted_members(tie);
  return std::any_of(ties.begin(), ties.end(),
                     [&](const Tie& other) { return sorted_members(other) == members; });
}

std::string interval(double lo, double hi, char close) {
  std::string text = "[";  // appended piecewise: GCC 12 warns falsely on "[" + ... (-Wrestrict)
  text.append(number(lo)).append(", ").append(number(hi)).push_back(close);
  return text;
}

void compare_betas(const BetaDistribution& a, const BetaDistribution& b,
                   std::vector<FieldChange>& fields) {
  using Kind = BetaDistribution::Kind;
  const auto kind = [](Kind k) { return std::string(name_of(BetaDistribution::kKindNames, k)); };
  if (a.count != b.count)
    fields.push_back({"betas.count", std::to_string(a.count), std::to_string(b.count)});
  if (a.kind != b.kind) fields.push_back({"betas.distribution", kind(a.kind), kind(b.kind)});
  if (a.kind == Kind::kUniform && b.kind == Kind::kUniform &&
      !(same(a.lo, b.lo) && same(a.hi, b.hi)))
    fields.push_back({"betas.range", interval(a.lo, a.hi, ')'), interval(b.lo, b.hi, ')')});
  if (a.kind == Kind::kNormal && b.kind == Kind::kNormal) {
    if (!same(a.mean, b.mean)) fields.push_back({"betas.mean", number(a.mean), number(b.mean)});
    if (!same(a.stddev, b.stddev))
      fields.push_back({"betas.std", number(a.stddev), number(b.stddev)});
  }
  const auto clamp = [](const std::optional<Bound>& c) {
    return c ? interval(c->lo, c->hi, ']') : std::string("none");
  };
  if (a.clamp.has_value() != b.clamp.has_value() ||
      (a.clamp && !(same(a.clamp->lo, b.clamp->lo) && same(a.clamp->hi, b.clamp->hi))))
    fields.push_back({"betas.clamp", clamp(a.clamp), clamp(b.clamp)});
}

}  // namespace

std::string TableDiff::component_name(Component c) const {
  return joints[c.joint] + "." + std::string(kAxes[c.axis]);
}

std::string format_degrees(Bound bound) {
  const double scale = 180.0 / std::numbers::pi;
  if (bound.fixed()) return number(bound.lo * scale);
  return interval(bound.lo * scale, bound.hi * scale, ']');
}

// Every joint either table names, a's first: the tables compared on one index space.
std::vector<std::string> joint_union(const RangeTable& a, const RangeTable& b) {
  std::vector<std::string> joints = a.joints;
  for (const std::string& name : b.joints)
    if (a.joint_index(name) < 0) joints.push_back(name);
  return joints;
}

TableDiff diff_tables(const RangeTable& a_table, const RangeTable& b_table) {
  TableDiff diff;
  diff.joints = joint_union(a_table, b_table);
  const RangeTable a = resolve_table(a_table, diff.joints, "the compared joints").table;
  const RangeTable b = resolve_table(b_table, diff.joints, "the compared joints").table;
  if (a.representation != b.representation)
    diff.fields.push_back({"representation", std::string(to_string(a.representation)),
                           std::string(to_string(b.representation))});
  for (int j = 0; j < a.joint_count(); ++j)
    for (int axis = 0; axis < 3; ++axis)
      if (!same(a.bounds[j][axis], b.bounds[j][axis]))
        diff.bounds.push_back({{j, axis}, a.bounds[j][axis], b.bounds[j][axis]});
  const auto draw = [](const RangeTable& owner, const Tie& tie) {
    const Component first = tie.members.front();
    return owner.bounds[first.joint][first.axis];
  };
  for (const Tie& tie : a.ties)
    if (!has_tie(b.ties, tie)) diff.ties.push_back({TieChange::Side::kOnlyInA, tie, draw(a, tie)});
  for (const Tie& tie : b.ties)
    if (!has_tie(a.ties, tie)) diff.ties.push_back({TieChange::Side::kOnlyInB, tie, draw(b, tie)});
  compare_betas(a.betas, b.betas, diff.fields);
  return diff;
}

std::string format_diff(const TableDiff& diff, const RangeTable& a, const RangeTable& b) {
  std::ostringstream out;
  out << "--- " << a.source.string() << " (" << a.name << ")\n";
  out << "+++ " << b.source.string() << " (" << b.name << ")\n";
  const auto field = [&](const std::string& name) {
    out << std::left << std::setw(20) << name << std::right;
  };
  for (const FieldChange& f : diff.fields) {
    if (f.field != "representation") continue;
    field(f.field);
    out << f.a << " -> " << f.b << "\n";
  }
  if (!diff.bounds.empty()) out << "bounds (degrees):\n";
  for (const BoundChange& c : diff.bounds) {
    out << "  ";
    field(diff.component_name(c.component));
    out << format_degrees(c.a) << " -> " << format_degrees(c.b) << "\n";
  }
  if (!diff.ties.empty()) out << "ties:\n";
  for (const TieChange& t : diff.ties) {
    out << (t.side == TieChange::Side::kOnlyInA ? "  - " : "  + ") << t.tie.name << ":";
    for (Component c : t.tie.members)
      out << " " << diff.component_name(c);
    out << "  (one draw from " << format_degrees(t.draw) << ")\n";
  }
  bool betas_header = false;
  for (const FieldChange& f : diff.fields) {
    if (f.field == "representation") continue;
    if (!betas_header) out << "betas:\n";
    betas_header = true;
    out << "  ";
    field(f.field);
    out << f.a << " -> " << f.b << "\n";
  }
  if (diff.empty())
    out << "no differences\n";
  else
    out << diff.size() << (diff.size() == 1 ? " difference\n" : " differences\n");
  return out.str();
}

}  // namespace smplsynth::ranges
