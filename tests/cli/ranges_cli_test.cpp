// `smplsynth ranges validate` and `smplsynth ranges diff`, run in-process.
#include <gtest/gtest.h>

#include <sstream>

#include "cli/run_smplsynth.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;

std::string shipped(std::string_view name) {
  return (data_path("../../ranges") / name).string();
}
std::string bad(std::string_view name) {
  return (data_path("ranges") / name).string();
}

bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

TEST(RangesCli, ValidateAcceptsTheShippedTablesAndPrintsThePerJointTable) {
  const Result r = smplsynth({"ranges", "validate", "--strict", shipped("npt-paper.toml"),
                              shipped("npt-code.toml"), shipped("npt-code-straight.toml")});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "npt-paper.toml: valid (0 errors, 0 warnings)")) << r.out;
  EXPECT_TRUE(contains(r.out, "npt-code-straight.toml: valid (0 errors, 0 warnings)"));
  EXPECT_TRUE(contains(r.out, "   1  left_hip        [-90, 0]                  0")) << r.out;
  EXPECT_TRUE(contains(r.out, "[-1, 1] (spine)"));
  EXPECT_TRUE(contains(r.out, "  betas: 10, uniform [-4, 4)"));
}

// Every command that reads a table takes a shipped table's name as well as a path: the name reads
// the same bytes as the file under ranges/.
TEST(RangesCli, EveryCommandTakesTheShippedTablesByName) {
  const Result by_name = smplsynth({"ranges", "validate", "npt-code"});
  ASSERT_EQ(by_name.status, 0) << by_name.err;
  const Result by_path = smplsynth({"ranges", "validate", shipped("npt-code.toml")});
  std::string renamed = by_path.out;
  for (std::size_t at; (at = renamed.find(shipped("npt-code.toml"))) != std::string::npos;)
    renamed.replace(at, shipped("npt-code.toml").size(), "npt-code");
  EXPECT_EQ(by_name.out, renamed);
  EXPECT_TRUE(contains(by_name.out, "npt-code: valid (0 errors, 0 warnings)")) << by_name.out;
  const Result diff = smplsynth({"ranges", "diff", "npt-paper", "npt-code"});
  EXPECT_EQ(diff.status, 0) << diff.err;
  EXPECT_TRUE(contains(diff.out, "left_wrist.x        [-10, 10] -> [-20, 20]")) << diff.out;

  smplsynth::testing::ScratchDir dir;
  const std::string a = (dir / "a.npz").string(), b = (dir / "b.npz").string();
  ASSERT_EQ(smplsynth({"ranges", "sample", "--ranges", "npt-code", "--count", "3", "--seed", "1",
                       "--out", a, "--quiet"})
                .status,
            0);
  ASSERT_EQ(smplsynth({"ranges", "sample", "--ranges", shipped("npt-code.toml"), "--count", "3",
                       "--seed", "1", "--out", b, "--quiet"})
                .status,
            0);
  EXPECT_EQ(smplsynth::testing::read_text(a), smplsynth::testing::read_text(b));

  const Result misspelt = smplsynth({"ranges", "sample", "--ranges", "npt-cod", "--count", "1",
                                     "--seed", "1", "--out", (dir / "c.npz").string()});
  EXPECT_NE(misspelt.status, 0);
  EXPECT_TRUE(contains(misspelt.err, "no such file; unknown shipped table 'npt-cod'; expected "
                                     "hands, mano-left, mano-right, npt-code, npt-code-straight, "
                                     "npt-paper or smal"))
      << misspelt.err;
  EXPECT_TRUE(contains(misspelt.err, "did you mean 'npt-code'?")) << misspelt.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.npz"));
}

TEST(RangesCli, ValidateSaysWhichJointsAreNotListed) {
  const Result r = smplsynth({"ranges", "validate", bad("valid_radians.toml")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "not listed (fixed at 0): pelvis left_hip")) << r.out;
  EXPECT_TRUE(contains(r.out, "   4  left_knee       [0, 85.9437]")) << r.out;
}

TEST(RangesCli, ValidateFailsWithEveryFindingOfAnInvalidFile) {
  const Result r = smplsynth({"ranges", "validate", bad("many_findings.toml")});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(contains(r.out,
                       "many_findings.toml:4:9: error: unknown joint 'left_elbw' (not a joint of "
                       "SMPL, SMPL+H, SMPL-X, MANO or SMAL); did you mean 'left_elbow'?"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "many_findings.toml:8:5: error: right_knee.x: lo > hi"));
  EXPECT_TRUE(contains(r.out, "many_findings.toml:11:5: warning: left_knee.x"));
  EXPECT_TRUE(contains(r.out, "invalid (2 errors, 1 warning)"));
  EXPECT_TRUE(contains(r.err, "smplsynth: error: ranges validate: 1 of 1 file is invalid"));
}

TEST(RangesCli, WarningsFailOnlyWithStrict) {
  EXPECT_EQ(smplsynth({"ranges", "validate", bad("anatomy_knee.toml")}).status, 0);
  const Result strict = smplsynth({"ranges", "validate", "--strict", bad("anatomy_knee.toml")});
  EXPECT_EQ(strict.status, 1);
  EXPECT_TRUE(contains(strict.out, "warnings are errors with --strict")) << strict.out;
}

TEST(RangesCli, ValidateRunsThePlausibilityCheckOnAModel) {
  const Result r =
      smplsynth({"ranges", "validate", shipped("npt-paper.toml"), "--model",
                 data_path("tiny_model.npz").string(), "--samples", "8", "--seed", "3"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "plausibility on ")) << r.out;
  EXPECT_TRUE(contains(r.out, "(8 samples, seed 3)"));
}

TEST(RangesCli, DiffPaperVersusCode) {
  const Result r =
      smplsynth({"ranges", "diff", shipped("npt-paper.toml"), shipped("npt-code.toml")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "  left_foot.x         [-1, 1] -> 0\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  neck.x              [-3, 3] -> [-1, 1]\n"));
  EXPECT_TRUE(contains(r.out, "  right_wrist.z       [-10, 10] -> [-20, 20]\n"));
  EXPECT_TRUE(contains(r.out, "  + spine: spine1.x spine1.y spine1.z spine2.x"));
  EXPECT_TRUE(contains(r.out, "  + left-arm-y: left_collar.y left_shoulder.y"));
  EXPECT_TRUE(contains(r.out, "24 differences\n"));
  EXPECT_EQ(smplsynth({"ranges", "diff", "--exit-code", shipped("npt-paper.toml"),
                       shipped("npt-code.toml")})
                .status,
            1);
  const Result same = smplsynth(
      {"ranges", "diff", "--exit-code", shipped("npt-code.toml"), shipped("npt-code.toml")});
  EXPECT_EQ(same.status, 0);
  EXPECT_TRUE(contains(same.out, "no differences"));
}

TEST(RangesCli, DiffOfAnInvalidFileFailsWithItsPosition) {
  const Result r = smplsynth({"ranges", "diff", shipped("npt-paper.toml"), bad("syntax.toml")});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(contains(r.err, "syntax.toml:5:13: Error while parsing array")) << r.err;
}

}  // namespace
}  // namespace smplsynth::cli
