// Range tables by joint name for the whole SMPL family: tables read once, resolved for a model's
// joints, joined with '+'; the shipped hand and SMAL tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "smplsynth/body/family.hpp"
#include "smplsynth/body/model.hpp"
#include "smplsynth/ranges/sampler.hpp"
#include "smplsynth/ranges/table_file.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

using smplsynth::testing::kDegree;

RangeTable shipped_table(std::string_view name) {
  return load_table(testing::data_path("../../ranges") / name);
}

std::vector<std::string> family_joints(body::ModelFamily family) {
  const auto names = body::family_layout(family).joint_names;
  return {names.begin(), names.end()};
}

std::vector<float> drawn_pose(const RangeTable& table, std::uint64_t k) {
  std::vector<float> pose(3 * std::size_t(table.joint_count()));
  Sampler(table).pose(7, 0, k, pose);
  return pose;
}

TEST(FamilyTables, AnSmplTableForSmplIsTheTableAsReadAndDrawsTheSamePoses) {
  const RangeTable table = shipped_table("npt-code.toml");
  const ResolvedTable resolved = resolve_table(table, body::smpl_joint_names(), "SMPL");
  EXPECT_TRUE(resolved.dropped.empty());
  EXPECT_EQ(resolved.table.joints, table.joints);
  for (std::uint64_t k = 0; k < 20; ++k) EXPECT_EQ(drawn_pose(resolved.table, k), drawn_pose(table, k));
}

TEST(FamilyTables, AnSmplBodyTableOnSmplhKeepsTheBodyAndLeavesOutSmplsHandJoints) {
  const RangeTable table = shipped_table("npt-code.toml");
  const std::vector<std::string> smplh = family_joints(body::ModelFamily::kSmplh);
  const ResolvedTable resolved = resolve_table(table, smplh, "SMPL+H model");
  EXPECT_EQ(resolved.dropped, (std::vector<std::string>{"left_hand", "right_hand"}));
  ASSERT_EQ(resolved.table.joint_count(), 52);
  // Each body joint keeps its bounds by name; the fingers are held at 0.
  for (int j = 0; j < 22; ++j) {
    const int t = table.joint_index(smplh[j]);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(resolved.table.bounds[j][a].lo, table.bounds[t][a].lo) << smplh[j];
      EXPECT_EQ(resolved.table.bounds[j][a].hi, table.bounds[t][a].hi) << smplh[j];
    }
  }
  for (std::uint64_t k = 0; k < 50; ++k) {
    const std::vector<float> pose = drawn_pose(resolved.table, k);
    ASSERT_EQ(pose.size(), 156u);
    for (std::size_t c = 3 * 22; c < pose.size(); ++c) EXPECT_EQ(pose[c], 0.0f);
  }
  // The spine tie of npt-code (one draw for spine1-3) survives the re-indexing.
  const std::vector<float> pose = drawn_pose(resolved.table, 3);
  EXPECT_EQ(pose[3 * 3], pose[3 * 6]);
  EXPECT_EQ(pose[3 * 6], pose[3 * 9]);
}

TEST(FamilyTables, JoinedBodyAndHandTablesPoseEveryJointOfSmplx) {
  const std::vector<RangeTable> parts = {shipped_table("npt-code.toml"),
                                         shipped_table("hands.toml")};
  const RangeTable joined = join_tables(parts);
  const std::vector<std::string> smplx = family_joints(body::ModelFamily::kSmplx);
  const ResolvedTable resolved = resolve_table(joined, smplx, "SMPL-X model");
  ASSERT_EQ(resolved.table.joint_count(), 55);
  EXPECT_EQ(resolved.table.betas.count, parts[0].betas.count);  // betas from the first table
  // AAOS: a finger's PIP flexes 0-100 degrees, towards the palm: -z on the left, +z on the right.
  const int left_pip = resolved.table.joint_index("left_index2");
  const int right_pip = resolved.table.joint_index("right_index2");
  EXPECT_NEAR(resolved.table.bounds[left_pip][2].lo, -100 * kDegree, 1e-12);
  EXPECT_NEAR(resolved.table.bounds[right_pip][2].hi, 100 * kDegree, 1e-12);
  // The jaw and eyes are in neither table: held at 0.
  for (const char* still : {"jaw", "left_eye_smplhf", "right_eye_smplhf"})
    EXPECT_FALSE(resolved.table.listed[resolved.table.joint_index(still)]) << still;
  int flexed = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    const std::vector<float> pose = drawn_pose(resolved.table, k);
    flexed += pose[3 * left_pip + 2] < -0.1f ? 1 : 0;
    EXPECT_LE(pose[3 * left_pip + 2], 0.0f);
  }
  EXPECT_GT(flexed, 10);
}

TEST(FamilyTables, JoiningRefusesAJointFromTwoTables) {
  const std::vector<RangeTable> parts = {shipped_table("npt-code.toml"),
                                         shipped_table("npt-paper.toml")};
  EXPECT_TRUE(testing::throws_error_with([&] { join_tables(parts); },
                                         {"npt-code.toml + ", "npt-paper.toml",
                                          "both tables list joint 'pelvis'"}));
}

TEST(FamilyTables, ManoTablesAreTheHalvesOfTheHandTable) {
  const RangeTable hands = shipped_table("hands.toml");
  for (const auto& [file, prefix] : {std::pair{"mano-right.toml", "right_"},
                                     std::pair{"mano-left.toml", "left_"}}) {
    const RangeTable mano = shipped_table(file);
    const ResolvedTable resolved =
        resolve_table(mano, family_joints(body::ModelFamily::kMano), "MANO");
    EXPECT_TRUE(resolved.dropped.empty());
    for (int j = 1; j < 16; ++j) {
      const std::string name = resolved.table.joints[j];
      const int h = hands.joint_index(prefix + name);
      ASSERT_GE(h, 0) << name;
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(resolved.table.bounds[j][a].lo, hands.bounds[h][a].lo) << file << " " << name;
        EXPECT_EQ(resolved.table.bounds[j][a].hi, hands.bounds[h][a].hi) << file << " " << name;
      }
    }
  }
}

TEST(FamilyTables, TheSmalTableBoundsSmalsJointsAndNoHumanOnes) {
  const RangeTable smal = shipped_table("smal.toml");
  const ResolvedTable resolved =
      resolve_table(smal, family_joints(body::ModelFamily::kSmal), "SMAL");
  EXPECT_TRUE(resolved.dropped.empty());
  ASSERT_EQ(resolved.table.joint_count(), 33);
  for (int j = 0; j < 33; ++j) EXPECT_TRUE(resolved.table.listed[j]) << j;
  // SMALify's published limits, typed from joint_limits_prior.py: Tail1 y [-1.5, 1.4].
  const int tail1 = resolved.table.joint_index("Tail1");
  EXPECT_DOUBLE_EQ(resolved.table.bounds[tail1][1].lo, -1.5);
  EXPECT_DOUBLE_EQ(resolved.table.bounds[tail1][1].hi, 1.4);
  EXPECT_EQ(resolved.table.betas.count, 41);
  // On a human it shares only the names spine1-3 (other joints): an error that says so.
  EXPECT_TRUE(testing::throws_error_with(
      [&] { resolve_table(smal, body::smpl_joint_names(), "the default body"); },
      {"smal.toml", "bounds 3 of the joints of the default body and 30 it does not have",
       "written for another skeleton"}));
  // A hand table alone on a body without fingers, likewise.
  EXPECT_TRUE(testing::throws_error_with(
      [&] { resolve_table(shipped_table("hands.toml"), body::smpl_joint_names(), "SMPL"); },
      {"hands.toml", "bounds 0 of the joints of SMPL and 30"}));
}

TEST(FamilyTables, ATypoInAJointNameIsRefusedWithASuggestion) {
  EXPECT_TRUE(testing::throws_error_with(
      [] {
        parse_table("units = \"degrees\"\nrepresentation = \"axis-angle\"\n[joints.Tail9]\nx = 1\n",
                    "typo.toml");
      },
      {"typo.toml:3:9", "unknown joint 'Tail9'", "did you mean 'Tail1'?"}));
}

}  // namespace
}  // namespace smplsynth::ranges
