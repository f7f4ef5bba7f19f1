// `smplsynth ranges sample` and `smplsynth ranges clamp`, run in-process.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::ScratchDir;

constexpr std::string_view kTable = R"(name = "cli-test"
description = "a small table for the CLI tests"
units = "degrees"
representation = "axis-angle"

[joints]
pelvis = { x = [-2, 2], y = [-2, 2], z = [-2, 2] }
left_knee = { x = [0, 100], y = 0, z = 0 }
spine1 = { x = [-1, 1], y = [-1, 1], z = [-1, 1] }
spine2 = { x = [-1, 1], y = [-1, 1], z = [-1, 1] }
left_elbow = { x = 0, y = [-60, 0], z = 0 }

[[ties]]
name = "spine"
members = ["spine1", "spine2"]

[betas]
count = 10
distribution = "uniform"
range = [-4, 4]
)";

std::string write_table(const ScratchDir& dir) {
  const std::string path = (dir / "table.toml").string();
  smplsynth::testing::write_bytes(path, kTable);
  return path;
}

TEST(RangesCli, SampleWritesBetasAndPoseThatFeedForward) {
  ScratchDir dir;
  const std::string table = write_table(dir);
  const std::string p = (dir / "p.npz").string();
  const Result r =
      smplsynth({"ranges", "sample", "--ranges", table, "--count", "5", "--seed", "7", "--out", p});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sampled 5 poses"), std::string::npos) << r.out;
  const io::NpzArrays params = io::read_npz(p);
  EXPECT_EQ(params.at("betas").shape, (std::vector<std::int64_t>{5, 10}));
  EXPECT_EQ(params.at("betas").dtype, io::DType::kFloat32);
  EXPECT_EQ(params.at("pose").shape, (std::vector<std::int64_t>{5, 72}));
  EXPECT_EQ(params.at("pose").dtype, io::DType::kFloat32);
  const std::vector<float> pose = io::to_c_order<float>(params.at("pose"), "");
  for (int k = 0; k < 5; ++k) {
    EXPECT_GE(pose[72 * k + 12], 0.0f);
    EXPECT_LE(pose[72 * k + 12], static_cast<float>(100 * std::numbers::pi / 180));
    EXPECT_EQ(pose[72 * k + 9], pose[72 * k + 18]);  // tied
    EXPECT_EQ(pose[72 * k + 60], 0.0f);              // unlisted
  }
  // Same arguments, same bytes, whatever the thread count; another stream differs.
  const std::string again = (dir / "again.npz").string(), other = (dir / "other.npz").string();
  ASSERT_EQ(smplsynth({"ranges", "sample", "--ranges", table, "--count", "5", "--seed", "7",
                       "--out", again, "--threads", "1", "--quiet"})
                .status,
            0);
  EXPECT_EQ(io::read_file_bytes(p), io::read_file_bytes(again));
  ASSERT_EQ(smplsynth({"ranges", "sample", "--ranges", table, "--count", "5", "--seed", "7",
                       "--stream", "1", "--out", other, "--quiet"})
                .status,
            0);
  EXPECT_NE(io::read_file_bytes(p), io::read_file_bytes(other));

  const std::string o = (dir / "o.npz").string();
  const Result posed = smplsynth({"forward", "--params", p, "--out", o, "--quiet"});
  ASSERT_EQ(posed.status, 0) << posed.err;
  EXPECT_EQ(io::read_npz(o).at("vertices").shape, (std::vector<std::int64_t>{5, 6890, 3}));
}

TEST(RangesCli, ClampMovesOutOfRangePosesAndCopiesTheRest) {
  ScratchDir dir;
  const std::string table = write_table(dir);
  std::vector<double> pose(3 * 72, 0.0);
  pose[72 * 1 + 12] = 2.5;  // pose 1: left_knee.x beyond 100°
  pose[72 * 2 + 60] = 0.1;  // pose 2: left_wrist.x, unlisted (fixed at 0)
  pose[72 * 2 + 9] = 0.01;  // and spine1.x, tied to spine1 and spine2 (0): mean 0.01/6 rad
  const std::vector<float> transl = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  io::NpzArrays in;
  in["pose"] = io::make_ndarray<double>(pose, {3, 72});
  in["transl"] = io::make_ndarray<float>(transl, {3, 3});
  const std::string p = (dir / "p.npz").string(), q = (dir / "q.npz").string();
  io::write_npz(p, in);
  const Result r = smplsynth({"ranges", "clamp", "--ranges", table, "--in", p, "--out", q});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("clamped 3 poses"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 changed, 8 components moved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max change 43.239 deg"), std::string::npos) << r.out;
  const io::NpzArrays out = io::read_npz(q);
  EXPECT_EQ(out.at("pose").dtype, io::DType::kFloat32);
  EXPECT_EQ(io::to_c_order<float>(out.at("transl"), ""), transl);
  const std::vector<float> clamped = io::to_c_order<float>(out.at("pose"), "");
  EXPECT_NEAR(clamped[72 + 12], 100 * std::numbers::pi / 180, 1e-6);
  EXPECT_EQ(clamped[72 * 2 + 60], 0.0f);
  for (const int c : {9, 10, 11, 18, 19, 20})
    EXPECT_NEAR(clamped[72 * 2 + c], 0.01 / 6, 1e-7);

  // Clamping again changes nothing.
  const Result twice = smplsynth(
      {"ranges", "clamp", "--ranges", table, "--in", q, "--out", (dir / "r.npz").string()});
  ASSERT_EQ(twice.status, 0) << twice.err;
  EXPECT_NE(twice.out.find("0 changed, 0 components moved"), std::string::npos) << twice.out;
}

TEST(RangesCli, ClampRejectsBadInput) {
  ScratchDir dir;
  const std::string table = write_table(dir);
  const std::string p = (dir / "p.npz").string(), q = (dir / "q.npz").string();
  io::NpzArrays in;
  in["pose"] = io::make_ndarray<float>(std::vector<float>(70, 0.0f), {1, 70});
  io::write_npz(p, in);
  Result r = smplsynth({"ranges", "clamp", "--ranges", table, "--in", p, "--out", q});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("p.npz: pose: expected (B,72) (3 per joint of the model), got (1,70)"), std::string::npos) << r.err;
  std::vector<float> nan(72, 0.0f);
  nan[5] = NAN;
  in["pose"] = io::make_ndarray<float>(nan, {1, 72});
  io::write_npz(p, in);
  r = smplsynth({"ranges", "clamp", "--ranges", table, "--in", p, "--out", q});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("pose 0, component 5: expected a finite value"), std::string::npos) << r.err;
  in.erase("pose");
  in["betas"] = io::make_ndarray<float>(std::vector<float>(10, 0.0f), {1, 10});
  io::write_npz(p, in);
  r = smplsynth({"ranges", "clamp", "--ranges", table, "--in", p, "--out", q});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing key 'pose'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(q));
  r = smplsynth({"ranges", "sample", "--ranges", table, "--count", "0", "--seed", "1", "--out", q});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--count: expected at least 1"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(q));
}

}  // namespace
}  // namespace smplsynth::cli
