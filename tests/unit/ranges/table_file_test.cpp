// Pose-range table files: the shipped tables, Table 5 exactly, and one bad file per finding.
#include "smplsynth/ranges/table_file.hpp"

#include <gtest/gtest.h>


#include "smplsynth/core/error.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::throws_error_with;
using Severity = Finding::Severity;

using smplsynth::testing::kDegree;

std::filesystem::path shipped_table_path(std::string_view name) {
  return data_path("../../ranges") / name;
}
std::filesystem::path bad(std::string_view name) {
  return data_path("ranges") / name;
}

TEST(RangeTableFile, EveryShippedTableValidatesStrictly) {
  for (const char* name : {"npt-paper.toml", "npt-code.toml", "npt-code-straight.toml"}) {
    const Validation v = validate_table_file(shipped_table_path(name));
    EXPECT_TRUE(v.ok(/*strict=*/true))
        << name << ": " << (v.findings.empty() ? "" : to_string(v.findings[0]));
    ASSERT_TRUE(v.table.has_value()) << name;
    EXPECT_EQ(v.table->units, Units::kDegrees);
    EXPECT_EQ(v.table->representation, Representation::kAxisAngle);
    for (int j = 0; j < body::kSmplJointCount; ++j)
      EXPECT_TRUE(v.table->listed[j]) << name << " " << j;
    EXPECT_EQ(v.table->betas.count, 10);
    EXPECT_EQ(v.table->betas.kind, BetaDistribution::Kind::kUniform);
    EXPECT_EQ(v.table->betas.lo, -4.0);
    EXPECT_EQ(v.table->betas.hi, 4.0);
    EXPECT_FALSE(v.table->betas.clamp.has_value());
  }
}

// Table 5 of the NPT supplementary, typed from the seed (degrees, x / y / z, lo and hi; a fixed
// value is lo == hi). Row k is SMPL joint k − 1.
constexpr double kTable5[24][3][2] = {
    {{-2, 2}, {-2, 2}, {-2, 2}},        // 1 pelvis
    {{-90, 0}, {0, 0}, {0, 40}},        // 2 left_hip
    {{-90, 0}, {0, 0}, {-40, 0}},       // 3 right_hip
    {{-1, 1}, {-1, 1}, {-1, 1}},        // 4 spine1
    {{0, 100}, {0, 0}, {0, 0}},         // 5 left_knee
    {{0, 100}, {0, 0}, {0, 0}},         // 6 right_knee
    {{-1, 1}, {-1, 1}, {-1, 1}},        // 7 spine2
    {{-10, 10}, {-10, 10}, {-1, 1}},    // 8 left_ankle
    {{-10, 10}, {-10, 10}, {-1, 1}},    // 9 right_ankle
    {{-1, 1}, {-1, 1}, {-1, 1}},        // 10 spine3
    {{-1, 1}, {-1, 1}, {-1, 1}},        // 11 left_foot
    {{-1, 1}, {-1, 1}, {-1, 1}},        // 12 right_foot
    {{-3, 3}, {-3, 3}, {-3, 3}},        // 13 neck
    {{0, 0}, {-30, 30}, {-30, 30}},     // 14 left_collar
    {{0, 0}, {-30, 30}, {-30, 30}},     // 15 right_collar
    {{-3, 3}, {-3, 3}, {-3, 3}},        // 16 head
    {{0, 0}, {-30, 30}, {-30, 30}},     // 17 left_shoulder
    {{0, 0}, {-30, 30}, {-30, 30}},     // 18 right_shoulder
    {{0, 0}, {-60, 0}, {0, 0}},         // 19 left_elbow
    {{0, 0}, {0, 60}, {0, 0}},          // 20 right_elbow
    {{-10, 10}, {-10, 10}, {-10, 10}},  // 21 left_wrist
    {{-10, 10}, {-10, 10}, {-10, 10}},  // 22 right_wrist
    {{-5, 5}, {0, 10}, {-10, 0}},       // 23 left_hand
    {{-5, 5}, {-10, 0}, {0, 10}},       // 24 right_hand
};

TEST(RangeTableFile, PaperTableIsTable5Exactly) {
  const RangeTable table = load_table(shipped_table_path("npt-paper.toml"));
  EXPECT_EQ(table.name, "npt-paper");
  EXPECT_TRUE(table.ties.empty());
  for (int j = 0; j < 24; ++j)
    for (int a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(table.bounds[j][a].lo, kTable5[j][a][0] * kDegree) << j << " " << a;
      EXPECT_DOUBLE_EQ(table.bounds[j][a].hi, kTable5[j][a][1] * kDegree) << j << " " << a;
    }
}

TEST(RangeTableFile, CodeTableHasTheReleasedGeneratorsTies) {
  const RangeTable table = load_table(shipped_table_path("npt-code.toml"));
  ASSERT_EQ(table.ties.size(), 6u);
  EXPECT_EQ(table.ties[0].name, "spine");
  EXPECT_EQ(table.ties[0].members.size(), 9u);
  EXPECT_EQ(table.ties[1].name, "neck-head");
  ASSERT_EQ(table.ties[1].members.size(), 6u);  // "neck", "head": all three axes each
  EXPECT_EQ(table.ties[1].members[0], (Component{12, 0}));
  EXPECT_EQ(table.ties[1].members[5], (Component{15, 2}));
  EXPECT_EQ(table.ties[2].members, (std::vector<Component>{{13, 1}, {16, 1}}));
  EXPECT_DOUBLE_EQ(table.bounds[20][0].hi, 20 * kDegree);  // wrists ±20
  EXPECT_TRUE(table.bounds[10][1].fixed());                // feet fixed
}

TEST(RangeTableFile, RadiansAndNormalBetas) {
  const RangeTable table = load_table(bad("valid_radians.toml"));
  EXPECT_EQ(table.units, Units::kRadians);
  EXPECT_EQ(table.representation, Representation::kEulerXyz);
  EXPECT_DOUBLE_EQ(table.bounds[4][0].hi, 1.5);
  EXPECT_TRUE(table.listed[4]);
  EXPECT_FALSE(table.listed[0]);  // not listed: fixed at 0
  EXPECT_TRUE(table.bounds[0][0].fixed());
  EXPECT_EQ(table.betas.count, 16);
  EXPECT_EQ(table.betas.kind, BetaDistribution::Kind::kNormal);
  EXPECT_DOUBLE_EQ(table.betas.stddev, 1.5);
  ASSERT_TRUE(table.betas.clamp.has_value());
  EXPECT_DOUBLE_EQ(table.betas.clamp->hi, 3.0);
}

struct BadFile {
  const char* file;
  Severity severity;
  std::string message;  // the whole "file:line:column: severity: message" tail after the dir
};

// What an unknown joint's message says it is not.
const std::string kNotAFamilyJoint = "(not a joint of SMPL, SMPL+H, SMPL-X, MANO or SMAL)";

class RangeTableBadFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(RangeTableBadFile, ReportsItsFinding) {
  const BadFile& c = GetParam();
  const Validation v = validate_table_file(bad(c.file));
  ASSERT_EQ(v.findings.size(), 1u)
      << c.file << ": " << (v.findings.empty() ? "" : to_string(v.findings[1]));
  const Finding& f = v.findings[0];
  EXPECT_EQ(f.severity, c.severity);
  const std::string text = to_string(f);
  const std::string prefix = bad("").string();
  ASSERT_TRUE(text.starts_with(prefix)) << text;
  EXPECT_EQ(text.substr(prefix.size()), c.message);
  if (c.severity == Severity::kError) {
    EXPECT_FALSE(v.table.has_value());
    EXPECT_FALSE(v.ok(false));
    EXPECT_TRUE(throws_error_with([&] { load_table(bad(c.file)); }, {f.where, f.message}));
  } else {
    EXPECT_TRUE(v.ok(false));
    EXPECT_FALSE(v.ok(true));
    EXPECT_NO_THROW(load_table(bad(c.file)));
  }
}

constexpr Severity kError = Severity::kError, kWarning = Severity::kWarning;

INSTANTIATE_TEST_SUITE_P(
    RangeTableFile, RangeTableBadFile,
    ::testing::Values(
        BadFile{"syntax.toml", kError,
                "syntax.toml:5:13: error: Error while parsing array: encountered end-of-file"},
        BadFile{"duplicate_key.toml", kError,
                "duplicate_key.toml:6:5: error: Error while parsing key-value pair: cannot "
                "redefine existing array 'x' (duplicate key)"},
        BadFile{"unknown_joint.toml", kError,
                "unknown_joint.toml:4:9: error: unknown joint 'left_elbw' " + kNotAFamilyJoint +
                    "; did you mean 'left_elbow'?"},
        BadFile{"unknown_axis.toml", kError,
                "unknown_axis.toml:5:1: error: joints.left_hip: unknown key 'w'; expected x, y or "
                "z; did you mean 'x'?"},
        BadFile{"lo_above_hi.toml", kError,
                "lo_above_hi.toml:5:5: error: left_hip.x: lo > hi in [10, -10]"},
        BadFile{"bad_bound.toml", kError,
                "bad_bound.toml:5:5: error: left_hip.x: expected [lo, hi] or a fixed number, got "
                "a string"},
        BadFile{"hard_limit.toml", kWarning,
                "hard_limit.toml:5:5: warning: pelvis.y: [-200, 0]° exceeds the hard limit "
                "|angle| <= 180°"},
        BadFile{"anatomy_knee.toml", kWarning,
                "anatomy_knee.toml:5:5: warning: left_knee.x: [-10, 100]° leaves the anatomical "
                "range [0, 120]° (Rajagopal et al. 2016, knee_angle_l [0, 120])"},
        BadFile{"unknown_units.toml", kError,
                "unknown_units.toml:1:9: error: units: unknown units 'degree'; expected degrees or "
                "radians; did you mean 'degrees'?"},
        BadFile{"missing_units.toml", kError,
                "missing_units.toml: error: missing key 'units' (\"degrees\" or \"radians\")"},
        BadFile{"tie_unknown_joint.toml", kError,
                "tie_unknown_joint.toml:9:24: error: tie 'spine': member 'spin2.x': unknown joint "
                "'spin2' " + kNotAFamilyJoint + "; did you mean 'spine2'?"},
        BadFile{"tie_unknown_axis.toml", kError,
                "tie_unknown_axis.toml:10:24: error: tie 'spine': member 'spine1.w': unknown axis "
                "'w'; expected x, y or z; did you mean 'x'?"},
        BadFile{"tie_mixed.toml", kError,
                "tie_mixed.toml:10:29: error: tie 'collar': mixes fixed and ranged members: "
                "left_collar.y [-30, 30]° vs left_collar.x 0°"},
        BadFile{"tie_different_bounds.toml", kError,
                "tie_different_bounds.toml:12:29: error: tie 'arm': members have different "
                "bounds: left_collar.y [-30, 30]° vs left_shoulder.y [-20, 20]° (tied members "
                "share one draw from one bound)"},
        BadFile{"tie_overlap.toml", kError,
                "tie_overlap.toml:15:12: error: tie 'b': spine1.y is already in tie 'a' (a "
                "component can share only one draw)"},
        BadFile{"betas_count.toml", kError,
                "betas_count.toml:5:9: error: betas.count: expected an integer in [1, 300], got 0"},
        BadFile{"betas_distribution.toml", kError,
                "betas_distribution.toml:5:16: error: betas.distribution: unknown distribution "
                "'normall'; expected uniform or normal; did you mean 'normal'?"},
        BadFile{"betas_range.toml", kError,
                "betas_range.toml:6:9: error: betas.range: lo > hi in [4, -4]"},
        BadFile{"betas_std.toml", kError,
                "betas_std.toml:7:7: error: betas.std: expected a positive number, got -1"},
        BadFile{"betas_misplaced.toml", kError,
                "betas_misplaced.toml:7:8: error: betas.mean: applies to distribution = "
                "\"normal\", not this one"}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      return name;
    });

TEST(RangeTableFile, CollectsEveryFindingInFileOrder) {
  const Validation v = validate_table_file(bad("many_findings.toml"));
  ASSERT_EQ(v.findings.size(), 3u);
  EXPECT_NE(v.findings[0].message.find("did you mean 'left_elbow'?"), std::string::npos);
  EXPECT_TRUE(v.findings[0].where.ends_with("many_findings.toml:4:9"));
  EXPECT_TRUE(v.findings[1].where.ends_with(":8:5"));
  EXPECT_EQ(v.findings[2].severity, Severity::kWarning);
  EXPECT_EQ(v.count(Severity::kError), 2);
  EXPECT_FALSE(v.table.has_value());
}

TEST(RangeTableFile, MissingFileIsOneError) {
  const Validation v = validate_table_file(bad("no_such.toml"));
  ASSERT_EQ(v.findings.size(), 1u);
  EXPECT_EQ(v.findings[0].where, bad("no_such.toml").string());
  EXPECT_EQ(v.findings[0].message, "no such file");
  EXPECT_TRUE(throws_error_with([] { load_table(bad("no_such.toml")); }, {"no such file"}));
}

TEST(RangeTableFile, ParsesFromMemory) {
  const RangeTable t = parse_table(
      "units = \"degrees\"\nrepresentation = \"axis-angle\"\n"
      "joints.left_elbow = { y = [-60, 0] }\n",
      "memory.toml");
  EXPECT_EQ(t.name, "memory");
  EXPECT_DOUBLE_EQ(t.bounds[18][1].lo, -60 * kDegree);
  EXPECT_NE(t.text.find("left_elbow"), std::string::npos);
  EXPECT_TRUE(throws_error_with([] { parse_table("units = [", "m.toml"); }, {"m.toml:1:"}));
  EXPECT_TRUE(
      throws_error_with([] { parse_table(std::string("\xff\xfe\x00", 3), "b.toml"); }, {"b.toml"}));
  EXPECT_TRUE(throws_error_with(
      [] {
        parse_table("units = \"degrees\"\nrepresentation = \"axis-angle\"\nunit = 1\n", "k.toml");
      },
      {"k.toml:3:1", "unknown key 'unit'; expected name, description, units, representation, "
                     "joints, ties or betas; did you mean 'units'?"}));
  EXPECT_TRUE(throws_error_with(
      [] {
        parse_table(
            "units = \"radians\"\nrepresentation = \"axis-angle\"\n"
            "[joints.neck]\nx = [nan, 1]\n",
            "n.toml");
      },
      {"n.toml:4:6", "neck.x[0]: expected a finite number, got nan"}));
}

// Hardening (issue 20): text that crashed toml++ or produced NaN datasets is refused.
TEST(RangeTableFile, DeepNestingIsAnErrorNotAStackOverflow) {
  std::string dotted = "units = \"degrees\"\n";
  for (int k = 0; k < 50000; ++k)
    dotted += "a.";
  dotted += "a = 1\n";
  EXPECT_TRUE(throws_error_with([&] { parse_table(dotted, "deep.toml"); },
                                {"deep.toml:2:", "nested deeper than 32 levels"}));
  const std::string arrays = "x = " + std::string(40000, '[') + std::string(40000, ']') + "\n";
  EXPECT_TRUE(throws_error_with([&] { parse_table(arrays, "arrays.toml"); },
                                {"arrays.toml:1:", "nested deeper"}));
  // Dots inside strings and comments are not nesting.
  const std::string fine = "units = \"degrees\"\nrepresentation = \"axis-angle\"\n# " +
                           std::string(100, '.') + "\ndescription = \"" + std::string(100, '.') +
                           "\"\n";
  EXPECT_NO_THROW(parse_table(fine, "fine.toml"));
}

TEST(RangeTableFile, BetasFarOutsideTheShapeSpaceAreErrors) {
  const std::string head = "units = \"degrees\"\nrepresentation = \"axis-angle\"\n[betas]\n";
  EXPECT_TRUE(throws_error_with(
      [&] { parse_table(head + "distribution = \"normal\"\nstd = 1e308\n", "n.toml"); },
      {"n.toml:5:", "betas.std", "at most 100"}));
  EXPECT_TRUE(throws_error_with([&] { parse_table(head + "range = [-1e9, 4]\n", "u.toml"); },
                                {"u.toml:4:", "betas.range"}));
}

TEST(RangeTableFile, JointAnglesBeyondAFullTurnAreErrors) {
  const std::string head = "units = \"degrees\"\nrepresentation = \"axis-angle\"\n[joints]\n";
  EXPECT_TRUE(throws_error_with(
      [&] { parse_table(head + "left_knee = { y = [-1e308, 1e308] }\n", "d.toml"); },
      {"d.toml:4:", "left_knee.y", "within a full turn"}));
  const std::string radians = "units = \"radians\"\nrepresentation = \"axis-angle\"\n[joints]\n";
  EXPECT_TRUE(
      throws_error_with([&] { parse_table(radians + "left_knee = { x = [0, 7] }\n", "r.toml"); },
                        {"r.toml:4:", "left_knee.x", "±6.283 radians"}));
  EXPECT_NO_THROW(parse_table(head + "left_knee = { x = [-360, 360] }\n", "full.toml"));
}

}  // namespace
}  // namespace smplsynth::ranges
