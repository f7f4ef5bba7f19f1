// Tests for smplsynth/ranges/motion_file.hpp: the spec's syntax, frame selection and its rounding,
// AMASS-layout files (SMPL+H, SMPL-X whole and in parts, SMPL) mapped by joint name, folders in
// byte order, and the errors that name the file and the key.
#include "smplsynth/ranges/motion_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "smplsynth/body/family.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/io/npz.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

namespace fs = std::filesystem;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

// The value a motion file written here holds at (frame, column): distinct everywhere, and offset
// per file so that a folder's files can be told apart in the output.
double motion_value(double file_offset, std::int64_t frame, std::int64_t column) {
  return file_offset + 0.01 * static_cast<double>(frame) + 1e-4 * static_cast<double>(column);
}

io::NdArray motion_matrix(std::int64_t frames, std::int64_t columns, double file_offset,
                          std::int64_t first_column = 0) {
  std::vector<double> values;
  for (std::int64_t i = 0; i < frames; ++i)
    for (std::int64_t c = 0; c < columns; ++c)
      values.push_back(motion_value(file_offset, i, first_column + c));
  return io::make_ndarray<double>(values, {frames, columns});
}

io::NdArray motion_scalar(double value) {
  const std::vector<double> values = {value};
  return io::make_ndarray<double>(values, {});
}

// The keys of AMASS's SMPL+H release (family-facts §4.1) around `poses` (N,156).
io::NpzArrays amass_smplh_arrays(std::int64_t frames, double file_offset = 0.0) {
  io::NpzArrays arrays;
  arrays["poses"] = motion_matrix(frames, 156, file_offset);
  arrays["trans"] = motion_matrix(frames, 3, 50.0);
  arrays["betas"] = motion_matrix(1, 16, 7.0);
  arrays["betas"].shape = {16};
  const std::vector<std::string> gender = {"male"};
  arrays["gender"] = io::make_text_array(gender);
  arrays["gender"].shape = {};  // numpy's 0-d '<U4'
  arrays["mocap_framerate"] = motion_scalar(120.0);
  arrays["dmpls"] = motion_matrix(frames, 8, 60.0);
  return arrays;
}

// MoSh++'s SMPL-X file (§4.2): `poses` (N,165) and its part keys, unless `with_poses` is false.
io::NpzArrays mosh_smplx_arrays(std::int64_t frames, bool with_poses = true) {
  io::NpzArrays arrays;
  if (with_poses) arrays["poses"] = motion_matrix(frames, 165, 0.0);
  arrays["root_orient"] = motion_matrix(frames, 3, 0.0, 0);
  arrays["pose_body"] = motion_matrix(frames, 63, 0.0, 3);
  arrays["pose_jaw"] = motion_matrix(frames, 3, 0.0, 66);
  arrays["pose_eye"] = motion_matrix(frames, 6, 0.0, 69);
  arrays["pose_hand"] = motion_matrix(frames, 90, 0.0, 75);
  arrays["trans"] = motion_matrix(frames, 3, 50.0);
  arrays["mocap_frame_rate"] = motion_scalar(60.0);
  const std::vector<std::string> model = {"smplx"};
  arrays["surface_model_type"] = io::make_text_array(model);
  arrays["surface_model_type"].shape = {};
  return arrays;
}

fs::path write_motion(const fs::path& path, const io::NpzArrays& arrays) {
  fs::create_directories(path.parent_path());
  io::write_npz(path, arrays);
  return path;
}

std::span<const std::string> motion_target_joints(body::ModelFamily family) {
  return body::family_layout(family).joint_names;
}

MotionPoses read_motion_spec(const std::string& spec, body::ModelFamily target) {
  return read_motion_poses(parse_motion_spec(spec), motion_target_joints(target));
}

// `sha256sum`'s digest of a file: another implementation than ours.
std::string coreutils_sha256(const fs::path& path) {
  const std::string command = "sha256sum '" + path.string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  char digest[65] = {};
  const std::size_t got = std::fread(digest, 1, 64, pipe);
  pclose(pipe);
  return std::string(digest, got);
}

// -- the spec ----------------------------------------------------------------------------------

TEST(MotionSpec, ParsesThePathAndTheOptionsInEitherOrder) {
  const MotionSpec plain = parse_motion_spec("amass/CMU/01_01_poses.npz");
  EXPECT_EQ(plain.path, fs::path("amass/CMU/01_01_poses.npz"));
  EXPECT_EQ(plain.every, 1);
  EXPECT_EQ(plain.range_begin, 0.0);
  EXPECT_EQ(plain.range_end, 1.0);
  for (const char* text : {"a.npz:every=100:range=0.1-0.9", "a.npz:range=0.1-0.9:every=100"}) {
    const MotionSpec spec = parse_motion_spec(text);
    EXPECT_EQ(spec.path, fs::path("a.npz")) << text;
    EXPECT_EQ(spec.every, 100) << text;
    EXPECT_EQ(spec.range_begin, 0.1) << text;
    EXPECT_EQ(spec.range_end, 0.9) << text;
  }
  // Colons elsewhere belong to the path.
  EXPECT_EQ(parse_motion_spec("take:2/a.npz:every=3").path, fs::path("take:2/a.npz"));
  EXPECT_EQ(parse_motion_spec("runs/12:30").path, fs::path("runs/12:30"));
}

TEST(MotionSpec, RefusesBadOptionsNamingTheSpec) {
  EXPECT_TRUE(throws_error_with([] { parse_motion_spec("a.npz:every=0"); },
                                {"motion spec 'a.npz:every=0'", "every", "K ≥ 1", "'0'"}));
  EXPECT_TRUE(throws_error_with([] { parse_motion_spec("a.npz:every=1.5"); }, {"'1.5'"}));
  EXPECT_TRUE(throws_error_with([] { parse_motion_spec("a.npz:every="); }, {"every", "''"}));
  EXPECT_TRUE(throws_error_with([] { parse_motion_spec("a.npz:range=0.9-0.1"); },
                                {"range", "0 ≤ a < b ≤ 1", "'0.9-0.1'"}));
  for (const char* range : {"0.5", "0-1.5", "-0.1-0.5", "0.2-0.2", "a-b", "nan-1"})
    EXPECT_TRUE(throws_error_with(
        [range] { parse_motion_spec(std::string("a.npz:range=") + range); }, {"range"}))
        << range;
  EXPECT_TRUE(
      throws_error_with([] { parse_motion_spec("a.npz:every=2:every=3"); }, {"every given twice"}));
  EXPECT_TRUE(throws_error_with([] { parse_motion_spec("a.npz:evry=2"); },
                                {"unknown option 'evry'", "did you mean 'every'"}));
  EXPECT_TRUE(throws_error_with([] { parse_motion_spec(":every=2"); }, {"a folder"}));
}

// -- frame selection -------------------------------------------------------------------------

TEST(MotionFrames, RangeRoundsDownAtBothEndsAsNumpysSlices) {
  // AMASS's sample file: 601 frames, 10–90 %, every 100th: frames 60, 160, ..., 460 (< 540).
  const FrameSelection amass =
      select_frames(parse_motion_spec("a.npz:every=100:range=0.1-0.9"), 601);
  EXPECT_EQ(amass.begin, 60);
  EXPECT_EQ(amass.end, 540);
  EXPECT_EQ(amass.count(), 5);
  EXPECT_EQ(amass.frame(4), 460);
  // 0.57·100 is 56.99999999999999 in double: numpy's int(0.57*100) is 56, and so is begin.
  EXPECT_EQ(select_frames(parse_motion_spec("a.npz:range=0.57-1"), 100).begin, 56);
  const FrameSelection all = select_frames(parse_motion_spec("a.npz"), 7);
  EXPECT_EQ(all.begin, 0);
  EXPECT_EQ(all.end, 7);
  EXPECT_EQ(all.count(), 7);
  EXPECT_EQ(select_frames(parse_motion_spec("a.npz:every=3"), 7).count(), 3);  // 0, 3, 6
  EXPECT_EQ(select_frames(parse_motion_spec("a.npz:every=7"), 7).count(), 1);
  EXPECT_EQ(select_frames(parse_motion_spec("a.npz:range=0.1-0.19"), 5).count(), 0);  // [0, 0)
  EXPECT_EQ(select_frames(parse_motion_spec("a.npz"), 0).count(), 0);
  const std::int64_t huge = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(select_frames(parse_motion_spec("a.npz:every=" + std::to_string(huge)), 5).count(), 1);
}

TEST(MotionFrames, EveryAndRangeTakeTheFramesTheyName) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "walk_poses.npz", amass_smplh_arrays(20));
  // 20 frames, 0.25–0.75: 5 ≤ i < 15, every 4th: 5, 9, 13.
  const MotionPoses read =
      read_motion_spec(file.string() + ":range=0.25-0.75:every=4", body::ModelFamily::kSmplh);
  ASSERT_EQ(read.poses.rows(), 3);
  for (const int row : {0, 1, 2})
    EXPECT_EQ(read.poses(row, 0), static_cast<float>(motion_value(0.0, 5 + 4 * row, 0)));
  ASSERT_EQ(read.files.size(), 1u);
  EXPECT_EQ(read.files[0].frames, 20);
  EXPECT_EQ(read.files[0].frames_taken, 3);
  EXPECT_EQ(read_motion_spec(file.string() + ":every=8", body::ModelFamily::kSmplh).poses.rows(),
            3);
  EXPECT_EQ(read_motion_spec(file.string() + ":range=0.5-1", body::ModelFamily::kSmplh).poses(0, 0),
            static_cast<float>(motion_value(0.0, 10, 0)));
}

TEST(MotionFrames, ARangeTakingNoFramesIsAnError) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "short.npz", amass_smplh_arrays(5));
  EXPECT_TRUE(throws_error_with(
      [&] { read_motion_spec(file.string() + ":range=0.1-0.19", body::ModelFamily::kSmpl); },
      {file.string(), "range 0.1-0.19 takes no frames of its 5"}));
  const fs::path empty = write_motion(dir / "empty.npz", amass_smplh_arrays(0));
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(empty.string(), body::ModelFamily::kSmpl); },
                                {empty.string(), "no frames of its 0"}));
}

// -- mapping by joint name ---------------------------------------------------------------------

TEST(MotionMapping, SmplhToSmplKeepsTheBodyJointsAndZeroesTheHands) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "a.npz", amass_smplh_arrays(4));
  const MotionPoses read = read_motion_spec(file.string(), body::ModelFamily::kSmpl);
  ASSERT_EQ(read.poses.rows(), 4);
  ASSERT_EQ(read.poses.cols(), 72);
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 66; ++c)  // root and 21 body joints: SMPL+H's columns 0:66
      ASSERT_EQ(read.poses(i, c), static_cast<float>(motion_value(0.0, i, c))) << i << " " << c;
    for (int c = 66; c < 72; ++c)  // left_hand, right_hand
      ASSERT_EQ(read.poses(i, c), 0.0f) << i << " " << c;
  }
  EXPECT_EQ(read.files[0].layout, "smplh");
  EXPECT_EQ(read.files[0].frame_rate, 120.0);
}

TEST(MotionMapping, SmplhToSmplhIsTheIdentity) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "a.npz", amass_smplh_arrays(3));
  const MotionPoses read = read_motion_spec(file.string(), body::ModelFamily::kSmplh);
  ASSERT_EQ(read.poses.cols(), 156);
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 156; ++c)
      ASSERT_EQ(read.poses(i, c), static_cast<float>(motion_value(0.0, i, c))) << i << " " << c;
}

TEST(MotionMapping, SmplxToSmplDropsTheFaceAndTheHands) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "s_stageii.npz", mosh_smplx_arrays(3));
  const MotionPoses read = read_motion_spec(file.string(), body::ModelFamily::kSmpl);
  ASSERT_EQ(read.poses.cols(), 72);
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 66; ++c)
      ASSERT_EQ(read.poses(i, c), static_cast<float>(motion_value(0.0, i, c))) << i << " " << c;
    for (int c = 66; c < 72; ++c)
      ASSERT_EQ(read.poses(i, c), 0.0f);
  }
  EXPECT_EQ(read.files[0].layout, "smplx");
  EXPECT_EQ(read.files[0].frame_rate, 60.0);
}

TEST(MotionMapping, SmplxPartsToSmplhTakeTheHandsFromPoseHand) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "parts.npz", mosh_smplx_arrays(2, false));
  const MotionPoses read = read_motion_spec(file.string(), body::ModelFamily::kSmplh);
  ASSERT_EQ(read.poses.cols(), 156);
  // SMPL+H's columns 0:66 are SMPL-X's 0:66; its hands 66:156 are SMPL-X's 75:165 (after the jaw
  // and the eyes, which SMPL+H lacks).
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < 156; ++c) {
      const int smplx_column = c < 66 ? c : c + 9;
      ASSERT_EQ(read.poses(i, c), static_cast<float>(motion_value(0.0, i, smplx_column)))
          << i << " " << c;
    }
  EXPECT_EQ(read.files[0].layout, "parts (root_orient, pose_body, pose_jaw, pose_eye, pose_hand)");
}

TEST(MotionMapping, SmplToSmplxLeavesWhatSmplLacksAtZero) {
  ScratchDir dir;
  io::NpzArrays arrays;
  arrays["poses"] = motion_matrix(2, 72, 0.0);
  const fs::path file = write_motion(dir / "smpl.npz", arrays);
  const MotionPoses read = read_motion_spec(file.string(), body::ModelFamily::kSmplx);
  ASSERT_EQ(read.poses.cols(), 165);
  for (int c = 0; c < 165; ++c)
    EXPECT_EQ(read.poses(1, c), c < 66 ? static_cast<float>(motion_value(0.0, 1, c)) : 0.0f) << c;
  EXPECT_EQ(read.files[0].layout, "smpl");
  EXPECT_FALSE(read.files[0].frame_rate.has_value());
}

TEST(MotionMapping, ATargetSharingNoJointIsRefused) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "a.npz", amass_smplh_arrays(2));
  const std::vector<std::string> animal = {"root", "tail"};
  EXPECT_TRUE(throws_error_with(
      [&] { read_motion_poses(parse_motion_spec(file.string()), animal); },
      {file.string(), "none of the target's 2 joints (root, ...) is in its smplh layout"}));
}

// -- folders -----------------------------------------------------------------------------------

TEST(MotionFolder, ReadsEveryNpzBelowInByteOrderAndSkipsFilesWithoutPoses) {
  ScratchDir dir;
  // Written out of order; byte order of the relative paths: B.npz < a.npz < a/z.npz < b.npz
  // ('B' 0x42 < 'a' 0x61, '.' 0x2E < '/' 0x2F).
  write_motion(dir / "b.npz", amass_smplh_arrays(2, 4.0));
  write_motion(dir / "a" / "z.npz", amass_smplh_arrays(1, 3.0));
  write_motion(dir / "a.npz", amass_smplh_arrays(3, 2.0));
  write_motion(dir / "B.npz", amass_smplh_arrays(1, 1.0));
  io::NpzArrays shape;  // AMASS's per-subject shape.npz: betas and gender only
  shape["betas"] = motion_matrix(1, 16, 0.0);
  write_motion(dir / "a" / "shape.npz", shape);
  smplsynth::testing::write_bytes(dir / "a" / "notes.txt", "not a motion");

  const MotionPoses read = read_motion_spec(dir.path().string(), body::ModelFamily::kSmpl);
  const std::vector<fs::path> expected = {dir / "B.npz", dir / "a.npz", dir / "a/z.npz",
                                          dir / "b.npz"};
  ASSERT_EQ(read.files.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_EQ(read.files[k].path, expected[k]) << k;
  EXPECT_EQ(read.skipped, std::vector<fs::path>{dir / "a/shape.npz"});
  // Rows: B's frame, a's 3, a/z's 1, b's 2; each file's offset in its root's x.
  const std::vector<double> offsets = {1.0, 2.0, 2.0, 2.0, 3.0, 4.0, 4.0};
  const std::vector<std::int64_t> frames = {0, 0, 1, 2, 0, 0, 1};
  ASSERT_EQ(read.poses.rows(), 7);
  for (int row = 0; row < 7; ++row)
    EXPECT_EQ(read.poses(row, 0), static_cast<float>(motion_value(offsets[row], frames[row], 0)))
        << row;
}

TEST(MotionFolder, AFileTakingNoFramesCountsZeroUnlessAllDo) {
  ScratchDir dir;
  write_motion(dir / "long.npz", amass_smplh_arrays(10));
  write_motion(dir / "short.npz", amass_smplh_arrays(1));
  // 0.1-0.9 of 10 is 1 ≤ i < 9; of 1 it is [0, 0).
  const MotionPoses read =
      read_motion_spec(dir.path().string() + ":range=0.1-0.9", body::ModelFamily::kSmpl);
  ASSERT_EQ(read.files.size(), 2u);
  EXPECT_EQ(read.files[0].frames_taken, 8);
  EXPECT_EQ(read.files[1].frames_taken, 0);
  EXPECT_EQ(read.poses.rows(), 8);
  EXPECT_TRUE(throws_error_with(
      [&] { read_motion_spec(dir.path().string() + ":range=0.1-0.19", body::ModelFamily::kSmpl); },
      {dir.path().string(), "range 0.1-0.19 takes no frames of any of its 2 motion files"}));
}

TEST(MotionFolder, AFolderWithoutMotionFilesIsAnError) {
  ScratchDir dir;
  EXPECT_TRUE(
      throws_error_with([&] { read_motion_spec(dir.path().string(), body::ModelFamily::kSmpl); },
                        {dir.path().string(), "no .npz files"}));
  io::NpzArrays shape;
  shape["betas"] = motion_matrix(1, 16, 0.0);
  write_motion(dir / "shape.npz", shape);
  EXPECT_TRUE(
      throws_error_with([&] { read_motion_spec(dir.path().string(), body::ModelFamily::kSmpl); },
                        {dir.path().string(), "none of its 1 .npz files holds poses"}));
}

// -- errors naming the file and the key --------------------------------------------------------

TEST(MotionErrors, WrongShapesAndTypesNameTheFileAndTheKey) {
  ScratchDir dir;
  io::NpzArrays arrays = amass_smplh_arrays(4);
  arrays["poses"] = motion_matrix(4, 150, 0.0);
  const fs::path wide = write_motion(dir / "wide.npz", arrays);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(wide.string(), body::ModelFamily::kSmpl); },
                                {wide.string() + ": poses", "(N,156) SMPL+H", "got (4,150)"}));

  const std::vector<std::int64_t> integers(4 * 72, 0);
  arrays["poses"] = io::make_ndarray<std::int64_t>(integers, {4, 72});
  const fs::path typed = write_motion(dir / "typed.npz", arrays);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(typed.string(), body::ModelFamily::kSmpl); },
                                {typed.string() + ": poses", "float32 or float64", "int64"}));

  io::NpzArrays parts = mosh_smplx_arrays(4, false);
  parts["pose_body"] = motion_matrix(4, 60, 0.0);
  const fs::path body = write_motion(dir / "body.npz", parts);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(body.string(), body::ModelFamily::kSmpl); },
                                {body.string() + ": pose_body", "expected (4,63), got (4,60)"}));
  parts = mosh_smplx_arrays(4, false);
  parts["pose_hand"] = motion_matrix(3, 90, 0.0);
  const fs::path hands = write_motion(dir / "hands.npz", parts);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(hands.string(), body::ModelFamily::kSmpl); },
                                {hands.string() + ": pose_hand", "expected (4,90), got (3,90)"}));

  arrays = amass_smplh_arrays(4);
  arrays["mocap_framerate"] = motion_matrix(1, 2, 0.0);
  const fs::path rate = write_motion(dir / "rate.npz", arrays);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(rate.string(), body::ModelFamily::kSmpl); },
                                {rate.string() + ": mocap_framerate", "shape ()", "(1,2)"}));
  arrays["mocap_framerate"] = motion_scalar(0.0);
  write_motion(rate, arrays);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(rate.string(), body::ModelFamily::kSmpl); },
                                {rate.string() + ": mocap_framerate", "> 0"}));
}

TEST(MotionErrors, AMissingKeyIsNamed) {
  ScratchDir dir;
  io::NpzArrays arrays = amass_smplh_arrays(2);
  arrays.erase("poses");
  const fs::path file = write_motion(dir / "nothing.npz", arrays);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(file.string(), body::ModelFamily::kSmpl); },
                                {file.string(), "missing key 'poses'"}));
  io::NpzArrays parts = mosh_smplx_arrays(2, false);
  parts.erase("pose_body");
  const fs::path half = write_motion(dir / "half.npz", parts);
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(half.string(), body::ModelFamily::kSmpl); },
                                {half.string(), "missing key 'pose_body'"}));
  EXPECT_TRUE(throws_error_with(
      [&] { read_motion_spec((dir / "absent.npz").string(), body::ModelFamily::kSmpl); },
      {(dir / "absent.npz").string()}));
}

TEST(MotionErrors, ANonFiniteValueOfATakenFrameIsNamed) {
  ScratchDir dir;
  io::NpzArrays arrays = amass_smplh_arrays(4);
  std::vector<double> poses = io::to_c_order<double>(arrays["poses"], "test");
  poses[2 * 156 + 100] = std::nan("");  // frame 2, a left-hand column
  poses[1 * 156 + 5] = std::numeric_limits<double>::infinity();
  arrays["poses"] = io::make_ndarray<double>(poses, {4, 156});
  const fs::path file = write_motion(dir / "nan.npz", arrays);
  EXPECT_TRUE(throws_error_with(
      [&] { read_motion_spec(file.string() + ":every=2", body::ModelFamily::kSmpl); },
      {file.string() + ": poses", "frame 2, column 100", "finite", "NaN"}));
  EXPECT_TRUE(throws_error_with([&] { read_motion_spec(file.string(), body::ModelFamily::kSmpl); },
                                {"frame 1, column 5", "inf"}));
  // Frames not taken are not read.
  EXPECT_EQ(read_motion_spec(file.string() + ":every=3", body::ModelFamily::kSmpl).poses.rows(), 2);
}

// -- the digest --------------------------------------------------------------------------------

TEST(MotionFileDigest, IsTheSha256OfTheFileAsSha256sumPrintsIt) {
  ScratchDir dir;
  const fs::path file = write_motion(dir / "a.npz", amass_smplh_arrays(3));
  const MotionPoses read = read_motion_spec(file.string(), body::ModelFamily::kSmpl);
  const std::string expected = coreutils_sha256(file);
  ASSERT_EQ(expected.size(), 64u);
  EXPECT_EQ(read.files[0].sha256, expected);
}

}  // namespace
}  // namespace smplsynth::ranges
