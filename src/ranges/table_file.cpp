#include "smplsynth/ranges/table_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

#include "smplsynth/body/family.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/ranges/anatomy.hpp"
#include "smplsynth/ranges/shipped.hpp"

namespace smplsynth::ranges {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr std::string_view kAxisNames[3] = {"x", "y", "z"};
// Rounding slack for comparisons against limits that a bound may equal exactly (±180°).
constexpr double kSlack = 1e-9;
// SMPL v1.1 has 300 shape components; no model has more.
constexpr std::int64_t kMostBetas = 300;

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// A bound as the file wrote it, in the file's units.
std::string bound_text(Bound b, double scale) {
  if (b.fixed()) return number_text(b.lo / scale);
  std::string text = "[";  // appended piecewise: GCC 12 warns falsely on "[" + ... (-Wrestrict)
  text.append(number_text(b.lo / scale)).append(", ").append(number_text(b.hi / scale));
  return text.append("]");
}

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

// toml++ parses dotted keys, arrays and inline tables recursively, so deep enough nesting
// overflows the stack (a 100 KB table of 50,000 dotted keys did). A range table needs 3 levels;
// kMaxNesting is far beyond that, and is checked before toml++ sees the text.
constexpr int kMaxNesting = 32;

// The first place where the text nests deeper than kMaxNesting: unclosed '[' / '{' (across lines)
// or '.' on one line, outside strings and comments.
std::optional<toml::source_position> too_deep(std::string_view text) {
  int open = 0, dots = 0;
  char quote = 0;
  bool comment = false, escaped = false;
  toml::source_position at{1, 0};
  for (const char c : text) {
    ++at.column;
    if (c == '\n') {
      ++at.line;
      at.column = 0;
      dots = 0;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (escaped)
        escaped = false;
      else if (c == '\\' && quote == '"')
        escaped = true;
      else if (c == quote)
        quote = 0;
      continue;
    }
    if (c == '#') comment = true;
    if (c == '"' || c == '\'') quote = c;
    if (c == ']' || c == '}') open = std::max(0, open - 1);
    if (((c == '[' || c == '{') && ++open > kMaxNesting) || (c == '.' && ++dots > kMaxNesting))
      return at;
  }
  return std::nullopt;
}

// Walks one parsed document, collecting findings and filling a RangeTable.
class Validator {
 public:
  explicit Validator(std::string_view source_name) : source_(source_name) {}

  Validation run(std::string_view text) {
    table_.source = source_;
    table_.text = std::string(text);
    table_.name = std::filesystem::path(source_).stem().string();
    toml::table document;
    if (const std::optional<toml::source_position> deep = too_deep(text)) {
      add(Finding::Severity::kError, toml::source_region{*deep, *deep, nullptr},
          "nested deeper than " + std::to_string(kMaxNesting) +
              " levels (dotted keys, arrays or inline tables); a range table needs 3");
      return finish();
    }
    try {
      document = toml::parse(text, source_);
    } catch (const toml::parse_error& e) {
      // toml++ stops at the first syntax error (duplicate keys included).
      std::string message(e.description());
      if (message.find("redefine") != std::string::npos) message += " (duplicate key)";
      add(Finding::Severity::kError, e.source(), std::move(message));
      return finish();
    }
    read_document(document);
    return finish();
  }

 private:
  using Severity = Finding::Severity;

  struct Positioned {
    Finding finding;
    std::uint32_t line, column;
  };

  void add(Severity severity, const toml::source_region& region, std::string message) {
    std::string where = source_;
    if (region.begin.line > 0)
      where += ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
    findings_.push_back(
        {{severity, where, std::move(message)}, region.begin.line, region.begin.column});
  }
  void error(const toml::source_region& region, std::string message) {
    add(Severity::kError, region, std::move(message));
  }
  void warning(const toml::source_region& region, std::string message) {
    add(Severity::kWarning, region, std::move(message));
  }

  Validation finish() {
    // File order; findings without a position (line 0) first.
    std::stable_sort(findings_.begin(), findings_.end(), [](const auto& a, const auto& b) {
      return std::tie(a.line, a.column) < std::tie(b.line, b.column);
    });
    Validation v;
    for (Positioned& p : findings_)
      v.findings.push_back(std::move(p.finding));
    if (v.count(Severity::kError) == 0) v.table = std::move(table_);
    return v;
  }

  std::optional<std::string> string_value(const toml::node& node, std::string_view key) {
    if (const auto* s = node.as_string()) return s->get();
    error(node.source(),
          std::string(key) + ": expected a string, got " + std::string(type_name(node)));
    return std::nullopt;
  }

  std::optional<double> number_value(const toml::node& node, std::string_view key) {
    if (!node.is_number()) {
      error(node.source(),
            std::string(key) + ": expected a number, got " + std::string(type_name(node)));
      return std::nullopt;
    }
    const double v = node.value<double>().value_or(0.0);
    if (!std::isfinite(v)) {
      error(node.source(), std::string(key) + ": expected a finite number, got " + number_text(v));
      return std::nullopt;
    }
    return v;
  }

  // [lo, hi] (lo ≤ hi, or lo < hi when `strictly`) or, when `allow_fixed`, one number; in the
  // file's units (scale 1) or converted by `scale`.
  std::optional<Bound> bound_value(const toml::node& node, std::string_view key, double scale,
                                   bool allow_fixed, bool strictly = false) {
    if (allow_fixed && node.is_number()) {
      const auto v = number_value(node, key);
      if (!v) return std::nullopt;
      return Bound{*v * scale, *v * scale};
    }
    const toml::array* array = node.as_array();
    if (array == nullptr || array->size() != 2) {
      error(node.source(), std::string(key) + ": expected [lo, hi]" +
                               (allow_fixed ? " or a fixed number" : "") + ", got " +
                               (array ? "an array of " + std::to_string(array->size())
                                      : std::string(type_name(node))));
      return std::nullopt;
    }
    const auto lo = number_value((*array)[0], std::string(key) + "[0]");
    const auto hi = number_value((*array)[1], std::string(key) + "[1]");
    if (!lo || !hi) return std::nullopt;
    if (*lo > *hi || (strictly && *lo == *hi)) {
      error(node.source(), std::string(key) + ": lo > hi in [" + number_text(*lo) + ", " +
                               number_text(*hi) + "]" +
                               (strictly && *lo == *hi ? " (expected lo < hi)" : ""));
      return std::nullopt;
    }
    return Bound{*lo * scale, *hi * scale};
  }

  void unknown_key(const toml::key& key, std::string_view where,
                   std::span<const std::string> known) {
    error(key.source(), join_context(where, unknown_name("key", key.str(), known)));
  }

  // The value of an enum-valued key (`what` names its kind in the message); an error with the
  // known names and a suggestion for any other string.
  template <class E, std::size_t N>
  std::optional<E> named_value(const toml::node& n, const std::string& key, std::string_view what,
                               const std::array<NamedValue<E>, N>& names) {
    const auto s = string_value(n, key);
    if (!s) return std::nullopt;
    std::vector<std::string> known;
    for (const NamedValue<E>& named : names) {
      if (named.name == *s) return named.value;
      known.emplace_back(named.name);
    }
    error(n.source(), key + ": " + unknown_name(what, *s, known));
    return std::nullopt;
  }

  void read_document(const toml::table& document) {
    static const std::vector<std::string> kKeys = {
        "name", "description", "units", "representation", "joints", "ties", "betas"};
    for (auto&& [key, node] : document)
      if (std::find(kKeys.begin(), kKeys.end(), key.str()) == kKeys.end())
        unknown_key(key, "", kKeys);

    if (const toml::node* n = document.get("name"))
      if (auto s = string_value(*n, "name")) table_.name = *s;
    if (const toml::node* n = document.get("description"))
      if (auto s = string_value(*n, "description")) table_.description = *s;

    bool units_known = false;
    if (const toml::node* n = document.get("units")) {
      if (auto units = named_value(*n, "units", "units", kUnitsNames)) {
        table_.units = *units;
        units_known = true;
      }
    } else {
      error({}, "missing key 'units' (\"degrees\" or \"radians\")");
    }
    if (const toml::node* n = document.get("representation")) {
      if (auto representation =
              named_value(*n, "representation", "representation", kRepresentationNames))
        table_.representation = *representation;
    } else {
      error({}, "missing key 'representation' (\"axis-angle\" or \"euler-xyz\")");
    }

    if (const toml::node* n = document.get("joints")) {
      if (!units_known) {
        // Without units the numbers mean nothing; the units error above says why.
      } else if (const toml::table* joints = n->as_table()) {
        read_joints(*joints);
      } else {
        error(n->source(),
              "joints: expected a table ([joints.NAME]), got " + std::string(type_name(*n)));
      }
    }
    if (const toml::node* n = document.get("ties")) {
      if (const toml::array* ties = n->as_array())
        read_ties(*ties);
      else
        error(n->source(),
              "ties: expected an array of tables ([[ties]]), got " + std::string(type_name(*n)));
    }
    if (const toml::node* n = document.get("betas")) {
      if (const toml::table* betas = n->as_table())
        read_betas(*betas);
      else
        error(n->source(), "betas: expected a table ([betas]), got " + std::string(type_name(*n)));
    }
    if (units_known) check_limits();
  }

  // The index of joint `name` (a key or a tie member) in table_.joints, adding a joint of another
  // SMPL-family tree the first time it is named; nullopt (and an error) for any other name.
  std::optional<int> joint_named(const std::string& name, const toml::source_region& region,
                                 std::string_view context) {
    if (const int j = table_.joint_index(name); j >= 0) return j;
    const auto known = body::family_joint_names();
    if (std::ranges::find(known, name) != known.end()) {
      const int j = table_.add_joint(name);
      regions_.emplace_back();
      given_.emplace_back();
      return j;
    }
    const std::string hint = did_you_mean(name, known);
    error(region, std::string(context) + "unknown joint '" + name +
                      "' (not a joint of SMPL, SMPL+H, SMPL-X, MANO or SMAL)" +
                      (hint.empty() ? "" : "; " + hint));
    return std::nullopt;
  }

  void read_joints(const toml::table& joints) {
    const double scale = table_.units == Units::kDegrees ? kDegree : 1.0;
    static const std::vector<std::string> kAxes = {"x", "y", "z"};
    for (auto&& [key, node] : joints) {
      const std::optional<int> found = joint_named(std::string(key.str()), key.source(), "");
      if (!found) continue;
      const int j = *found;
      const std::string& joint = table_.joints[j];
      const toml::table* axes = node.as_table();
      if (axes == nullptr) {
        error(node.source(), "joints." + joint + ": expected a table of x, y, z, got " +
                                 std::string(type_name(node)));
        continue;
      }
      table_.listed[j] = true;
      for (auto&& [axis_key, value] : *axes) {
        const auto a = std::find(kAxes.begin(), kAxes.end(), axis_key.str());
        if (a == kAxes.end()) {
          unknown_key(axis_key, "joints." + joint, kAxes);
          continue;
        }
        const int axis = int(a - kAxes.begin());
        const std::string name = joint + "." + *a;
        if (auto b = bound_value(value, name, /*scale=*/1.0, /*allow_fixed=*/true)) {
          // An Euler angle beyond a full turn is a mistake (1e308 degrees made poses of 3.4e38).
          if (std::max(std::abs(b->lo), std::abs(b->hi)) * scale > 2 * M_PI + 1e-9) {
            error(value.source(), name + ": [" + number_text(b->lo) + ", " + number_text(b->hi) +
                                      "]: expected angles within a full turn (±360 degrees, " +
                                      "±6.283 radians)");
            continue;
          }
          table_.file_bounds[j][axis] = *b;
          table_.bounds[j][axis] = {b->lo * scale, b->hi * scale};
          regions_[j][axis] = value.source();
          given_[j][axis] = true;
        }
      }
    }
  }

  // "joint.axis", or "joint" for its three axes.
  std::vector<Component> parse_member(const toml::node& node, std::string_view tie) {
    const auto text = string_value(node, std::string(tie) + ": members");
    if (!text) return {};
    const std::string_view member = *text;
    const std::size_t dot = member.find('.');
    const std::string joint(member.substr(0, dot));
    const std::optional<int> found =
        joint_named(joint, node.source(), std::string(tie) + ": member '" + *text + "': ");
    if (!found) return {};
    const int j = *found;
    if (dot == std::string_view::npos) return {{j, 0}, {j, 1}, {j, 2}};
    const std::string_view axis = member.substr(dot + 1);
    for (int a = 0; a < 3; ++a)
      if (axis == kAxisNames[a]) return {{j, a}};
    static const std::vector<std::string> kAxes(std::begin(kAxisNames), std::end(kAxisNames));
    error(node.source(), std::string(tie) + ": member '" + *text +
                             "': " + unknown_name("axis", axis, kAxes));
    return {};
  }

  // The tie each component is in, by its label, while the ties are read.
  using TieOwners = std::map<std::pair<int, int>, std::string>;

  void read_ties(const toml::array& ties) {
    TieOwners owner;
    for (std::size_t t = 0; t < ties.size(); ++t) read_tie(ties[t], t, owner);
  }

  // ties[t]: its name, its members, their bounds. A tie without readable members is not kept.
  void read_tie(const toml::node& node, std::size_t t, TieOwners& owner) {
    static const std::vector<std::string> kKeys = {"name", "members"};
    const std::string label = "ties[" + std::to_string(t) + "]";
    const toml::table* tie = node.as_table();
    if (tie == nullptr) {
      error(node.source(),
            label + ": expected a table ([[ties]]), got " + std::string(type_name(node)));
      return;
    }
    for (auto&& [key, value] : *tie)
      if (std::find(kKeys.begin(), kKeys.end(), key.str()) == kKeys.end())
        unknown_key(key, label, kKeys);
    Tie result;
    if (const toml::node* n = tie->get("name")) {
      if (auto s = string_value(*n, label + ".name")) result.name = *s;
    } else {
      error(tie->source(), label + ": missing key 'name'");
    }
    const std::string what = result.name.empty() ? label : "tie '" + result.name + "'";
    for (const Tie& other : table_.ties)
      if (!result.name.empty() && other.name == result.name)
        error(tie->get("name")->source(), "duplicate tie name '" + result.name + "'");
    const toml::node* members_node = tie->get("members");
    if (members_node == nullptr) {
      error(tie->source(), what + ": missing key 'members'");
      return;
    }
    const toml::array* members = members_node->as_array();
    if (members == nullptr) {
      error(members_node->source(), what +
                                        ": members: expected an array of \"joint.axis\" "
                                        "strings, got " +
                                        std::string(type_name(*members_node)));
      return;
    }
    std::vector<toml::source_region> member_regions;
    bool members_ok = read_tie_members(*members, what, owner, result, member_regions);
    if (members_ok && result.members.size() < 2) {
      error(members_node->source(), what + ": a tie needs at least 2 members, got " +
                                        std::to_string(result.members.size()));
      members_ok = false;
    }
    if (members_ok) check_tie_bounds(result, what, member_regions);
    table_.ties.push_back(std::move(result));
  }

  // The "joint.axis" members of tie `what` into result.members (with their source regions);
  // false when one is unreadable, listed twice, or already in another tie.
  bool read_tie_members(const toml::array& members, const std::string& what, TieOwners& owner,
                        Tie& result, std::vector<toml::source_region>& member_regions) {
    bool members_ok = true;
    for (const toml::node& m : members) {
      const std::vector<Component> parsed = parse_member(m, what);
      if (parsed.empty()) members_ok = false;
      for (Component c : parsed) {
        std::string& previous = owner[{c.joint, c.axis}];
        if (std::find(result.members.begin(), result.members.end(), c) != result.members.end()) {
          error(m.source(), what + ": " + table_.component_name(c) + " is listed twice");
          members_ok = false;
        } else if (!previous.empty()) {
          error(m.source(), what + ": " + table_.component_name(c) + " is already in " + previous +
                                " (a component can share only one draw)");
          members_ok = false;
        } else {
          previous = what;
          result.members.push_back(c);
          member_regions.push_back(m.source());
        }
      }
    }
    return members_ok;
  }

  void check_tie_bounds(const Tie& tie, const std::string& what,
                        const std::vector<toml::source_region>& regions) {
    const double scale = table_.units == Units::kDegrees ? kDegree : 1.0;
    const std::string units = table_.units == Units::kDegrees ? "°" : " rad";
    const auto describe = [&](Component c) {
      const Bound b = table_.bounds[c.joint][c.axis];
      return table_.component_name(c) + " " + bound_text(b, scale) + units +
             (given_[c.joint][c.axis] ? "" : " (not given: fixed at 0)");
    };
    const Component first = tie.members[0];
    const Bound b0 = table_.bounds[first.joint][first.axis];
    bool all_fixed = b0.fixed();
    for (std::size_t i = 1; i < tie.members.size(); ++i) {
      const Component c = tie.members[i];
      const Bound b = table_.bounds[c.joint][c.axis];
      all_fixed = all_fixed && b.fixed();
      if (b.fixed() != b0.fixed()) {
        error(regions[i],
              what + ": mixes fixed and ranged members: " + describe(first) + " vs " + describe(c));
        return;
      }
      if (std::abs(b.lo - b0.lo) > kSlack || std::abs(b.hi - b0.hi) > kSlack) {
        error(regions[i], what + ": members have different bounds: " + describe(first) + " vs " +
                              describe(c) + " (tied members share one draw from one bound)");
        return;
      }
    }
    if (all_fixed)
      warning(regions[0], what + ": every member is fixed at " + bound_text(b0, scale) + units +
                              ": the tie draws nothing");
  }

  void read_betas(const toml::table& betas) {
    static const std::vector<std::string> kKeys = {"count", "distribution", "range",
                                                   "mean",  "std",          "clamp"};
    for (auto&& [key, node] : betas)
      if (std::find(kKeys.begin(), kKeys.end(), key.str()) == kKeys.end())
        unknown_key(key, "betas", kKeys);
    read_beta_count(betas);
    if (!read_beta_kind(betas)) return;  // the other keys depend on the distribution
    if (table_.betas.kind == BetaDistribution::Kind::kUniform)
      read_uniform_betas(betas);
    else
      read_normal_betas(betas);
    if (const toml::node* n = betas.get("clamp"))
      if (auto b = bound_value(*n, "betas.clamp", 1.0, false, /*strictly=*/true);
          b && sane_beta(*n, "betas.clamp", b->lo) && sane_beta(*n, "betas.clamp", b->hi))
        table_.betas.clamp = *b;
  }

  void read_beta_count(const toml::table& betas) {
    const toml::node* n = betas.get("count");
    if (n == nullptr) return;
    const auto* count = n->as_integer();
    if (count == nullptr || count->get() < 1 || count->get() > kMostBetas)
      error(n->source(), "betas.count: expected an integer in [1, " + std::to_string(kMostBetas) +
                             "], got " +
                             (count ? std::to_string(count->get()) : std::string(type_name(*n))));
    else
      table_.betas.count = int(count->get());
  }

  // False when the distribution is unreadable (the keys that depend on it are not read then).
  bool read_beta_kind(const toml::table& betas) {
    const toml::node* n = betas.get("distribution");
    if (n == nullptr) return true;  // uniform
    const auto kind =
        named_value(*n, "betas.distribution", "distribution", BetaDistribution::kKindNames);
    if (kind) table_.betas.kind = *kind;
    return kind.has_value();
  }

  // A key of the other distribution is an error, not silently ignored.
  void refuse_misplaced(const toml::table& betas, std::string_view key, std::string_view belongs) {
    if (const toml::node* n = betas.get(key))
      error(n->source(), "betas." + std::string(key) + ": applies to distribution = \"" +
                             std::string(belongs) + "\", not this one");
  }

  // Betas are coefficients of a shape space in which ±5 is already an extreme body; a value past
  // ±kMostBetaMagnitude is a mistake, and one near 1e308 turns every mesh into NaN.
  static constexpr double kMostBetaMagnitude = 100.0;
  bool sane_beta(const toml::node& node, std::string_view key, double value) {
    if (std::abs(value) <= kMostBetaMagnitude) return true;
    error(node.source(), std::string(key) + ": expected a magnitude of at most " +
                             number_text(kMostBetaMagnitude) + " (betas are shape-space " +
                             "coefficients), got " + number_text(value));
    return false;
  }

  void read_uniform_betas(const toml::table& betas) {
    refuse_misplaced(betas, "mean", "normal");
    refuse_misplaced(betas, "std", "normal");
    if (const toml::node* n = betas.get("range")) {
      const auto b = bound_value(*n, "betas.range", 1.0, false, /*strictly=*/true);
      if (b && sane_beta(*n, "betas.range", b->lo) && sane_beta(*n, "betas.range", b->hi)) {
        table_.betas.lo = b->lo;
        table_.betas.hi = b->hi;
      }
    } else if (betas.get("distribution") != nullptr) {
      error(betas.source(), "betas: distribution \"uniform\" needs range = [lo, hi]");
    }
  }

  void read_normal_betas(const toml::table& betas) {
    refuse_misplaced(betas, "range", "uniform");
    if (const toml::node* n = betas.get("mean"))
      if (auto v = number_value(*n, "betas.mean"); v && sane_beta(*n, "betas.mean", *v))
        table_.betas.mean = *v;
    const toml::node* n = betas.get("std");
    if (n == nullptr) {
      error(betas.source(), "betas: distribution \"normal\" needs std (and optionally mean)");
      return;
    }
    if (auto v = number_value(*n, "betas.std"); v && sane_beta(*n, "betas.std", *v)) {
      if (*v > 0)
        table_.betas.stddev = *v;
      else
        error(n->source(), "betas.std: expected a positive number, got " + number_text(*v));
    }
  }

  // Warnings: the hard ±180° limit and the anatomical limits (anatomy.hpp).
  void check_limits() {
    for (int j = 0; j < table_.joint_count(); ++j)
      for (int a = 0; a < 3; ++a) {
        const Bound b = table_.bounds[j][a];
        if (std::max(std::abs(b.lo), std::abs(b.hi)) > std::numbers::pi + kSlack)
          warning(regions_[j][a], table_.component_name({j, a}) + ": " + bound_text(b, kDegree) +
                                      "° exceeds the hard limit |angle| <= 180°");
      }
    for (const AnatomyViolation& v : check_anatomy(table_))
      warning(regions_[v.component.joint][v.component.axis], v.message);
  }

  std::string source_;
  RangeTable table_;
  std::vector<Positioned> findings_;
  // Per joint of table_.joints and axis: where the file gives its bound, and whether it does.
  std::vector<std::array<toml::source_region, 3>> regions_ =
      std::vector<std::array<toml::source_region, 3>>(table_.joint_count());
  std::vector<std::array<bool, 3>> given_ = std::vector<std::array<bool, 3>>(table_.joint_count());
};

}  // namespace

std::string_view to_string(Finding::Severity severity) {
  return severity == Finding::Severity::kError ? "error" : "warning";
}

std::string to_string(const Finding& finding) {
  return finding.where + ": " + std::string(to_string(finding.severity)) + ": " + finding.message;
}

bool Validation::ok(bool strict) const {
  return count(Finding::Severity::kError) == 0 &&
         (!strict || count(Finding::Severity::kWarning) == 0);
}

int Validation::count(Finding::Severity severity) const {
  return int(std::count_if(findings.begin(), findings.end(),
                           [&](const Finding& f) { return f.severity == severity; }));
}

Validation validate_table_text(std::string_view toml_text, std::string_view source_name) {
  return Validator(source_name).run(toml_text);
}

Validation validate_table_file(const std::filesystem::path& table) {
  const auto unreadable = [](std::string where, std::string why) {
    Validation v;
    v.findings.push_back({Finding::Severity::kError, std::move(where), std::move(why)});
    return v;
  };
  std::filesystem::path path;
  try {
    path = resolve_table_path(table.string());
  } catch (const Error& e) {
    // "NAME: no such file; unknown shipped table 'NAME'; expected ...; did you mean ...?"
    std::string why = e.what();
    const std::string where = table.string() + ": ";
    if (why.starts_with(where)) why.erase(0, where.size());
    return unreadable(table.string(), why);
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return unreadable(path.string(), "no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    return unreadable(path.string(), "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return unreadable(path.string(), "cannot open the file");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return unreadable(path.string(), "cannot read the file");
  Validation v = validate_table_text(text, path.string());
  if (v.table) v.table->source = path;
  return v;
}

namespace {
RangeTable table_or_throw(Validation v) {
  if (v.table) return std::move(*v.table);
  for (const Finding& f : v.findings)
    if (f.severity == Finding::Severity::kError) fail(f.where, f.message);
  SMPLSYNTH_CHECK(false);  // no table means at least one error
  std::abort();
}
}  // namespace

RangeTable load_table(const std::filesystem::path& table) {
  return naming_memory(table.string(), "reading it",
                       [&] { return table_or_throw(validate_table_file(table)); });
}

RangeTable parse_table(std::string_view toml_text, std::string_view source_name) {
  return table_or_throw(validate_table_text(toml_text, source_name));
}

}  // namespace smplsynth::ranges
