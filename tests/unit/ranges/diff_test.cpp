// Table differences: paper vs released code shows exactly docs/design.md §5's list.
#include "smplsynth/ranges/diff.hpp"

#include <gtest/gtest.h>

#include <set>

#include "smplsynth/body/model.hpp"
#include "smplsynth/ranges/table_file.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::kDegree;

RangeTable shipped(std::string_view name) {
  return load_table(data_path("../../ranges") / name);
}

int joint(std::string_view name) {
  const auto names = body::smpl_joint_names();
  return int(std::find(names.begin(), names.end(), name) - names.begin());
}

struct Expected {
  const char* joint;
  int axis;
  double a_lo, a_hi, b_lo, b_hi;  // degrees
};

void expect_bounds(const TableDiff& diff, const std::vector<Expected>& expected) {
  ASSERT_EQ(diff.bounds.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Expected& e = expected[i];
    const BoundChange& c = diff.bounds[i];
    EXPECT_EQ(c.component, (Component{joint(e.joint), e.axis})) << i;
    EXPECT_NEAR(c.a.lo, e.a_lo * kDegree, 1e-12) << e.joint;
    EXPECT_NEAR(c.a.hi, e.a_hi * kDegree, 1e-12) << e.joint;
    EXPECT_NEAR(c.b.lo, e.b_lo * kDegree, 1e-12) << e.joint;
    EXPECT_NEAR(c.b.hi, e.b_hi * kDegree, 1e-12) << e.joint;
  }
}

std::set<std::string> members(const Tie& tie) {
  std::set<std::string> names;
  for (Component c : tie.members)
    names.insert(body::smpl_joint_names()[c.joint] + "." + "xyz"[c.axis]);
  return names;
}

TEST(RangeDiff, PaperVersusCodeIsExactlyTheReleasedGeneratorsDifferences) {
  const TableDiff diff = diff_tables(shipped("npt-paper.toml"), shipped("npt-code.toml"));
  EXPECT_TRUE(diff.fields.empty());  // same representation and betas
  std::vector<Expected> expected;
  for (const char* foot : {"left_foot", "right_foot"})  // feet fixed at 0
    for (int a = 0; a < 3; ++a)
      expected.push_back({foot, a, -1, 1, 0, 0});
  for (const char* j : {"neck", "head"})  // one shared draw from ±1
    for (int a = 0; a < 3; ++a)
      expected.push_back({j, a, -3, 3, -1, 1});
  for (const char* wrist : {"left_wrist", "right_wrist"})  // wrists ±20
    for (int a = 0; a < 3; ++a)
      expected.push_back({wrist, a, -10, 10, -20, 20});
  expect_bounds(diff, expected);

  ASSERT_EQ(diff.ties.size(), 6u);
  for (const TieChange& t : diff.ties)
    EXPECT_EQ(t.side, TieChange::Side::kOnlyInB);
  EXPECT_EQ(members(diff.ties[0].tie),
            (std::set<std::string>{"spine1.x", "spine1.y", "spine1.z", "spine2.x", "spine2.y",
                                   "spine2.z", "spine3.x", "spine3.y", "spine3.z"}));
  EXPECT_EQ(members(diff.ties[1].tie),
            (std::set<std::string>{"neck.x", "neck.y", "neck.z", "head.x", "head.y", "head.z"}));
  EXPECT_EQ(members(diff.ties[2].tie), (std::set<std::string>{"left_collar.y", "left_shoulder.y"}));
  EXPECT_EQ(members(diff.ties[3].tie), (std::set<std::string>{"left_collar.z", "left_shoulder.z"}));
  EXPECT_EQ(members(diff.ties[4].tie),
            (std::set<std::string>{"right_collar.y", "right_shoulder.y"}));
  EXPECT_EQ(members(diff.ties[5].tie),
            (std::set<std::string>{"right_collar.z", "right_shoulder.z"}));
}

TEST(RangeDiff, StraightVariantChangesHipsKneesLeftAnkleAndWrists) {
  const TableDiff diff = diff_tables(shipped("npt-code.toml"), shipped("npt-code-straight.toml"));
  EXPECT_TRUE(diff.fields.empty());
  EXPECT_TRUE(diff.ties.empty());
  std::vector<Expected> expected = {
      {"left_hip", 2, 0, 40, 0, 5},        {"right_hip", 2, -40, 0, -5, 0},
      {"left_knee", 0, 0, 100, 0, 10},     {"right_knee", 0, 0, 100, 0, 10},
      {"left_ankle", 0, -10, 10, -10, 20},
  };
  for (const char* wrist : {"left_wrist", "right_wrist"})
    for (int a = 0; a < 3; ++a)
      expected.push_back({wrist, a, -20, 20, -10, 10});
  expect_bounds(diff, expected);
}

TEST(RangeDiff, ATableEqualsItselfAndTieNamesDoNotMatter) {
  RangeTable a = shipped("npt-code.toml");
  RangeTable b = a;
  EXPECT_TRUE(diff_tables(a, b).empty());
  b.ties[0].name = "renamed";
  std::reverse(b.ties[0].members.begin(), b.ties[0].members.end());
  EXPECT_TRUE(diff_tables(a, b).empty());
  EXPECT_NE(format_diff(diff_tables(a, b), a, b).find("no differences"), std::string::npos);
}

TEST(RangeDiff, BetasAndRepresentationAreCompared) {
  RangeTable a = shipped("npt-paper.toml");
  RangeTable b = a;
  b.representation = Representation::kEulerXyz;
  b.betas.count = 16;
  b.betas.clamp = Bound{-3, 3};
  const TableDiff diff = diff_tables(a, b);
  ASSERT_EQ(diff.fields.size(), 3u);
  EXPECT_EQ(diff.fields[0].field, "representation");
  EXPECT_EQ(diff.fields[1].field, "betas.count");
  EXPECT_EQ(diff.fields[1].a, "10");
  EXPECT_EQ(diff.fields[1].b, "16");
  EXPECT_EQ(diff.fields[2].field, "betas.clamp");
  EXPECT_EQ(diff.fields[2].b, "[-3, 3]");
  const std::string text = format_diff(diff, a, b);
  EXPECT_NE(text.find("representation      axis-angle -> euler-xyz"), std::string::npos) << text;
  EXPECT_NE(text.find("3 differences"), std::string::npos);
}

TEST(RangeDiff, FormatsBoundsInDegrees) {
  EXPECT_EQ(format_degrees({-90 * kDegree, 0}), "[-90, 0]");
  EXPECT_EQ(format_degrees({0, 0}), "0");
  EXPECT_EQ(format_degrees({-0.5 * kDegree, 2.25 * kDegree}), "[-0.5, 2.25]");
}

}  // namespace
}  // namespace smplsynth::ranges
