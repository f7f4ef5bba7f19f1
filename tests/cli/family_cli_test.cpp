// `model info` and `forward --params` on files of the SMPL family's layouts.
#include <gtest/gtest.h>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/full_pose.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/random_model.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "support/official_model_files.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;

io::NdArray family_cli_matrix(const RowMatrixXf& m) {
  return io::make_ndarray<float>(std::span(m.data(), m.size()), {m.rows(), m.cols()});
}

TEST(FamilyCli, ModelInfoNamesTheFamilyTheExpressionSpaceAndTheHands) {
  ScratchDir dir;
  const auto smplx = body::make_random_model(
      {.pose_blend = false, .family = body::ModelFamily::kSmplx, .smplx_v1_0 = true});
  testing::write_official_model(smplx, dir / "SMPLX_NEUTRAL.npz");
  const Result r = smplsynth({"model", "info", (dir / "SMPLX_NEUTRAL.npz").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* line :
       {"vertices:    10475", "joints:      55", "family:      SMPL-X (smplx)",
        "betas:       20 shape components", "expression:  10 of the 20 components (columns 10..19)",
        "hand PCA:    left and right: 45 components and a mean pose",
        "22  jaw              parent 15  (head)", "54  right_thumb3     parent 53"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;

  const Result tiny = smplsynth({"model", "info", data_path("tiny_model.npz").string()});
  EXPECT_NE(tiny.out.find("family:      SMPL (smpl)"), std::string::npos) << tiny.out;
  EXPECT_NE(tiny.out.find("expression:  none\nhand PCA:    absent\n"), std::string::npos);
}

TEST(FamilyCli, ForwardTakesSmplxArgumentsAsTheFullPose) {
  ScratchDir dir;
  const auto mano = body::make_random_model({.seed = 2, .family = body::ModelFamily::kMano});
  testing::write_official_model(mano, dir / "MANO_RIGHT.pkl");
  const RowMatrixXf orient = RowMatrixXf::Constant(2, 3, 0.1f), betas = RowMatrixXf::Ones(2, 4);
  RowMatrixXf pca(2, 6);
  pca << 0.5f, -0.25f, 0.125f, 0, 1, 2, -1, 0.5f, 0, 0, 0, 0.75f;
  io::NpzArrays smplx{{"global_orient", family_cli_matrix(orient)},
                      {"hand_pose", family_cli_matrix(pca)},
                      {"betas", family_cli_matrix(betas)}};
  io::write_npz(dir / "smplx.npz", smplx);
  const body::FullPose full =
      body::full_pose(mano, {{"global_orient", orient}, {"hand_pose", pca}, {"betas", betas}});
  io::write_npz(dir / "pose.npz",
                {{"pose", family_cli_matrix(full.pose)}, {"betas", family_cli_matrix(full.betas)}});
  for (const char* params : {"smplx.npz", "pose.npz"}) {
    const Result r = smplsynth({"forward", "--model", (dir / "MANO_RIGHT.pkl").string(), "--params",
                                (dir / params).string(), "--out",
                                (dir / (std::string(params) + ".out.npz")).string()});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(io::read_file_bytes(dir / "smplx.npz.out.npz"),
            io::read_file_bytes(dir / "pose.npz.out.npz"));

  // smplx's hand options as scalars of the file; its errors name the file and the argument.
  const auto forward = [&](const io::NpzArrays& arrays) {
    io::write_npz(dir / "p.npz", arrays);
    return smplsynth({"forward", "--model", (dir / "MANO_RIGHT.pkl").string(), "--params",
                      (dir / "p.npz").string(), "--out", (dir / "o.npz").string()});
  };
  const io::NpzArrays axis_angle{{"hand_pose", family_cli_matrix(RowMatrixXf::Zero(2, 45))}};
  EXPECT_TRUE(fails_with(
      forward(axis_angle), 1,
      {"p.npz: hand_pose: expected (B,6) PCA coefficients (num_pca_comps = 6), got (2,45)"}));
  io::NpzArrays no_pca = axis_angle;
  no_pca.emplace("use_pca", io::make_ndarray<std::int32_t>(std::vector<std::int32_t>{0}, {}));
  EXPECT_EQ(forward(no_pca).status, 0);
  io::NpzArrays both = smplx;
  both.emplace("pose", family_cli_matrix(full.pose));
  EXPECT_TRUE(fails_with(forward(both), 1,
                         {"p.npz: global_orient: smplx's arguments are an alternative to pose"}));
}

}  // namespace
}  // namespace smplsynth::cli
