// `smplsynth transfer` and `smplsynth bench transfer` / `bench skeleton`, run in-process. The
// independent reference is PyTorch (the committed fixtures: small random networks and their
// outputs), reached here through mesh files; on the default body's meshes the checks are the
// network's own bounds and bookkeeping (faces, vertex order, the identity's place), PMD
// recomputed from the files, and for the skeleton method the forward pass's ground truth.
#include <gtest/gtest.h>

#include <iostream>

#include <cmath>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/io/torch_checkpoint.hpp"
#include "smplsynth/transfer/metrics.hpp"
#include "smplsynth/transfer/npt_network.hpp"
#include "smplsynth/transfer/weights_file.hpp"
#include "support/test_data.hpp"
#include "support/weights_files.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;

constexpr double kParity = 1e-5;  // metres, max abs (the target)

using smplsynth::testing::transfer_fixture;

// Mesh `b` of a (B,V,3) fixture array, with faces (3k, 3k+1, 3k+2): any valid triangles do, the
// network does not read them.
io::TriangleMesh fixture_mesh(const io::NpzArrays& arrays, const std::string& key, int b) {
  const io::NdArray& array = arrays.at(key);
  const std::vector<float> values = io::to_c_order<float>(array, key);
  const auto V = static_cast<Eigen::Index>(array.shape[1]);
  io::TriangleMesh mesh;
  mesh.vertices = Eigen::Map<const RowMatrixXf>(values.data() + b * V * 3, V, 3);
  mesh.faces.resize(V / 3, 3);
  for (Eigen::Index f = 0; f < V / 3; ++f)
    mesh.faces.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  return mesh;
}

TEST(TransferCli, PairsMatchPyTorchThroughMeshFiles) {
  ScratchDir dir;
  const io::NpzArrays pairs = io::read_npz(data_path("transfer") / "small_pairs.npz");
  for (const std::string variant : {"original", "maxpool"}) {
    // All three input formats: PLY identity, OBJ and OFF poses.
    const io::TriangleMesh identity = fixture_mesh(pairs, "identity", 1);
    io::write_mesh(dir / "identity.ply", identity);
    const std::string pose_key = variant == "original" ? "pose" : "pose_maxpool";
    io::write_mesh(dir / "pose.obj", fixture_mesh(pairs, pose_key, 1));
    const std::vector<float> want = io::to_c_order<float>(pairs.at("out_" + variant), "out");
    const std::string h5 = (dir / (variant + ".h5")).string();
    ASSERT_EQ(
        smplsynth({"weights", "convert", transfer_fixture("small_" + variant + ".zip.pt"), h5, "--quiet"})
            .status,
        0);
    for (const std::string& weights : {transfer_fixture("small_" + variant + ".legacy.pt"),
                                       transfer_fixture("small_" + variant + ".zip.pt"), h5}) {
      for (const char* out : {"out.ply", "out.obj"}) {
        const Result r = smplsynth({"transfer", "--variant", variant, "--weights", weights,
                                    "--identity", (dir / "identity.ply").string(), "--pose",
                                    (dir / "pose.obj").string(), "--out", (dir / out).string()});
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("with NPT " + variant), std::string::npos) << r.out;
        const io::TriangleMesh got = io::read_mesh(dir / out);
        ASSERT_EQ(got.vertices.rows(), identity.vertices.rows());
        EXPECT_EQ(got.faces, identity.faces);
        const std::size_t second = static_cast<std::size_t>(identity.vertices.size());
        double worst = 0.0;
        for (Eigen::Index i = 0; i < got.vertices.size(); ++i)
          worst = std::max<double>(
              worst, std::abs(got.vertices.data()[i] - want[second + static_cast<std::size_t>(i)]));
        EXPECT_LT(worst, kParity) << variant << " " << weights << " " << out;
      }
    }
  }
}

TEST(TransferCli, AnOutputThatIsAnInputIsRefused) {
  // --out equal to --identity once overwrote the input (issue 20).
  ScratchDir dir;
  const io::NpzArrays pairs = io::read_npz(data_path("transfer") / "small_pairs.npz");
  io::write_mesh(dir / "identity.ply", fixture_mesh(pairs, "identity", 0));
  io::write_mesh(dir / "pose.ply", fixture_mesh(pairs, "pose", 0));
  const std::string before = testing::read_text(dir / "identity.ply");
  for (const std::string& out :
       {(dir / "identity.ply").string(), (dir / "." / "pose.ply").string()}) {
    const Result r = smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"),
                                "--identity", (dir / "identity.ply").string(), "--pose",
                                (dir / "pose.ply").string(), "--out", out});
    EXPECT_EQ(r.status, 1) << out;
    EXPECT_NE(r.err.find("--out: " + out + " is the input"), std::string::npos) << r.err;
  }
  EXPECT_EQ(testing::read_text(dir / "identity.ply"), before);
}

TEST(TransferCli, DefaultBodyMeshesWithTheFixtureWeights) {
  ScratchDir dir;
  const Result made = smplsynth({"generate", "--out", (dir / "obj").string(), "--layout", "npt-obj",
                                 "--identities", "2", "--poses", "2", "--quiet"});
  ASSERT_EQ(made.status, 0) << made.err;
  const std::string identity_file = (dir / "obj" / "id0_0.obj").string();
  const std::string pose_file = (dir / "obj" / "id1_1.obj").string();
  for (const std::string variant : {"original", "maxpool"}) {
    const std::string out = (dir / (variant + ".ply")).string();
    const Result r = smplsynth(
        {"transfer", "--variant", variant, "--weights", transfer_fixture("small_" + variant + ".legacy.pt"),
         "--identity", identity_file, "--pose", pose_file, "--out", out, "--threads", "2"});
    ASSERT_EQ(r.status, 0) << r.err;
    const io::TriangleMesh identity = io::read_mesh(identity_file);
    const io::TriangleMesh got = io::read_mesh(out);
    ASSERT_EQ(got.vertices.rows(), 6890);
    EXPECT_EQ(got.faces, identity.faces);  // 13776 faces, the identity's
    EXPECT_EQ(got.faces.rows(), 13776);
    // Output = 2·tanh(·) + the identity's box centre: every coordinate within 2 m of the centre.
    const Eigen::RowVector3f centre =
        (identity.vertices.colwise().minCoeff() + identity.vertices.colwise().maxCoeff()) / 2;
    EXPECT_TRUE(got.vertices.allFinite());
    EXPECT_LT((got.vertices.rowwise() - centre).cwiseAbs().maxCoeff(), 2.0f);
    // PLY is exact: the command wrote what the library computes for these meshes.
    transfer::NptNetwork network(
        transfer::load_npt_weights(transfer_fixture("small_" + variant + ".legacy.pt")),
        transfer::parse_npt_variant(variant, "variant"));
    EXPECT_EQ(got.vertices, network.transfer(identity.vertices, io::read_mesh(pose_file).vertices));
  }
}

TEST(TransferCli, DatasetSplitGetsPredictionsAndPmd) {
  ScratchDir dir;
  const Result made =
      smplsynth({"generate", "--out", (dir / "data").string(), "--identities", "3", "--poses", "4",
                 "--triplets", "5", "--shard-size", "2", "--seed", "3", "--quiet"});
  ASSERT_EQ(made.status, 0) << made.err;
  const Result r = smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"), "--from",
                              (dir / "data").string(), "--split", "train", "--out",
                              (dir / "pred").string(), "--batch", "2", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"triplets\":5"), std::string::npos) << r.out;

  const io::hdf5::Group pred = io::hdf5::File::open(dir / "pred" / "train.h5").root();
  const io::hdf5::Group data =
      io::hdf5::File::open(dir / "data" / "dataset.h5", io::hdf5::File::Mode::kRead,
                           io::hdf5::Sources::kFilesBesideIt)
          .root()
          .open_group("train");
  const io::NdArray vertices = pred.open_dataset("vertices").read();
  ASSERT_EQ(vertices.shape, (std::vector<std::int64_t>{5, 6890, 3}));
  const std::vector<float> predicted = io::to_c_order<float>(vertices, "vertices");
  const std::vector<float> targets =
      io::to_c_order<float>(data.open_group("target").open_dataset("vertices").read(), "target");
  const std::vector<double> pmd = io::to_c_order<double>(pred.open_dataset("pmd").read(), "pmd");
  double mean = 0.0;
  for (std::size_t n = 0; n < 5; ++n) {
    const Eigen::Map<const RowMatrixXf> p(predicted.data() + n * 6890 * 3, 6890, 3);
    const Eigen::Map<const RowMatrixXf> t(targets.data() + n * 6890 * 3, 6890, 3);
    EXPECT_DOUBLE_EQ(pmd[n], transfer::pmd(p, t)) << n;
    mean += pmd[n] / 5;
  }
  EXPECT_NEAR(pred.real_attribute("pmd_mean"), mean, 1e-12 * mean);
  EXPECT_EQ(pred.string_attribute("weights"), transfer_fixture("small_original.zip.pt"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pred" / "train.h5.partial"));

  const Result missing =
      smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"), "--from",
                 dir.path().string(), "--split", "train", "--out", (dir / "pred2").string()});
  EXPECT_TRUE(fails_with(missing, 1, {"no dataset.h5"}));
  const Result split =
      smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"), "--from",
                 (dir / "data").string(), "--split", "test", "--out", (dir / "pred").string()});
  EXPECT_TRUE(fails_with(split, 1, {"dataset.h5: unknown split 'test'; expected train"}));
  const Result into_dataset =
      smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"), "--from",
                 (dir / "data").string(), "--split", "train", "--out", (dir / "data").string()});
  EXPECT_TRUE(fails_with(into_dataset, 1, {"is the dataset folder"}));
  smplsynth::testing::write_bytes(dir / "file", "x");
  const Result onto_file =
      smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"), "--from",
                 (dir / "data").string(), "--split", "train", "--out", (dir / "file").string()});
  EXPECT_TRUE(fails_with(onto_file, 1, {"file: cannot create the output folder"}));
}

// Bad input: each case fails with status 1, a message naming the file or key, and no output.
class TransferCliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    const io::NpzArrays pairs = io::read_npz(data_path("transfer") / "small_pairs.npz");
    io::write_mesh(dir_ / "identity.obj", fixture_mesh(pairs, "identity", 0));
    io::write_mesh(dir_ / "pose.obj", fixture_mesh(pairs, "pose", 0));
    io::write_mesh(dir_ / "pose220.obj", fixture_mesh(pairs, "pose_maxpool", 0));
  }
  Result transfer(const std::string& weights, const std::string& identity = "identity.obj",
                  const std::string& pose = "pose.obj", const std::string& out = "out.obj") {
    return smplsynth({"transfer", "--weights", weights, "--identity", (dir_ / identity).string(),
                      "--pose", (dir_ / pose).string(), "--out", (dir_ / out).string()});
  }
  std::string path(std::string_view name) const { return (dir_ / name).string(); }
  void TearDown() override {
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out.obj"));
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out.obj.partial"));
  }
  ScratchDir dir_;
  const std::string weights_ = transfer_fixture("small_original.zip.pt");
};

TEST_F(TransferCliErrors, CheckpointOfAnotherArchitecture) {
  EXPECT_TRUE(fails_with(transfer(transfer_fixture("other_architecture.zip.pt")), 1,
                         {"smplsynth: error: ", "other_architecture.zip.pt",
                          "missing key 'encoder.conv1.weight'", "NPT network"}));
}

TEST_F(TransferCliErrors, TruncatedCheckpoints) {
  for (const char* name : {"small_original.zip.pt", "small_original.legacy.pt"}) {
    smplsynth::testing::write_truncated_copy(transfer_fixture(name), path(name), 20000);
    EXPECT_TRUE(fails_with(transfer(path(name)), 1, {name})) << name;
  }
  smplsynth::testing::write_truncated_copy(transfer_fixture("small_original.zip.pt"), path("empty.pt"), 0);
  EXPECT_TRUE(fails_with(transfer(path("empty.pt")), 1, {"empty.pt", "not a weights file"}));
}

TEST_F(TransferCliErrors, WrongDtypeMissingAndMisShapedKeys) {
  const io::StateDict dict = io::read_torch_checkpoint(weights_);
  io::StateDict f64 = dict, missing = dict, shaped = dict;
  for (io::NamedTensor& t : f64.tensors)
    if (t.key == "decoder.conv3.bias")
      t.array = io::make_ndarray<double>(std::vector<double>(8, 0.25), {8});
  std::erase_if(missing.tensors, [](const auto& t) { return t.key == "encoder.conv2.weight"; });
  for (io::NamedTensor& t : shaped.tensors)
    if (t.key == "decoder.spadain_block1.conv_res.weight")
      t.array = io::make_ndarray<float>(std::vector<float>(35 * 34), {35, 34, 1});
  smplsynth::testing::write_raw_hdf5_weights(path("f64.h5"), f64);
  smplsynth::testing::write_raw_hdf5_weights(path("missing.h5"), missing);
  smplsynth::testing::write_raw_hdf5_weights(path("shaped.h5"), shaped);
  EXPECT_TRUE(fails_with(transfer(path("f64.h5")), 1,
                         {"f64.h5: decoder.conv3.bias: expected float32, got float64"}));
  EXPECT_TRUE(fails_with(transfer(path("missing.h5")), 1,
                         {"missing.h5", "missing key 'encoder.conv2.weight'"}));
  EXPECT_TRUE(fails_with(transfer(path("shaped.h5")), 1,
                         {"shaped.h5: decoder.spadain_block1.conv_res.weight",
                          "expected shape (35,35,1), got (35,34,1)"}));
}

TEST_F(TransferCliErrors, MeshWithNaNOrNoFaces) {
  smplsynth::testing::write_bytes(dir_ / "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
  EXPECT_TRUE(fails_with(transfer(weights_, "nan.obj"), 1, {"nan.obj", "non-finite"}));
  smplsynth::testing::write_bytes(dir_ / "cloud.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_TRUE(
      fails_with(transfer(weights_, "identity.obj", "cloud.obj"), 1, {"cloud.obj", "no faces"}));
}

TEST_F(TransferCliErrors, DifferentVertexCountsWithTheOriginalVariant) {
  EXPECT_TRUE(fails_with(transfer(weights_, "identity.obj", "pose220.obj"), 1,
                         {"same vertex count", "has 300", "has 220", "--variant maxpool"}));
  // The max-pool variant takes them.
  const Result r = smplsynth({"transfer", "--variant", "maxpool", "--weights",
                              transfer_fixture("small_maxpool.zip.pt"), "--identity", path("identity.obj"),
                              "--pose", path("pose220.obj"), "--out", path("maxpool.obj")});
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(TransferCliErrors, UnknownOutputFormat) {
  EXPECT_TRUE(fails_with(transfer(weights_, "identity.obj", "pose.obj", "out.off"), 1,
                         {"out.off", "expected .obj or .ply"}));
}

TEST(TransferCli, UsageErrorsExitTwo) {
  const std::string w = transfer_fixture("small_original.zip.pt");
  EXPECT_EQ(
      smplsynth({"transfer", "--identity", "a.obj", "--pose", "b.obj", "--out", "o.obj"}).status,
      2);  // no --weights
  EXPECT_EQ(smplsynth({"transfer", "--weights", w, "--identity", "a.obj", "--out", "o.obj"}).status,
            2);                                                                    // no --pose
  EXPECT_EQ(smplsynth({"transfer", "--weights", w, "--out", "o.obj"}).status, 2);  // no inputs
  EXPECT_EQ(smplsynth({"transfer", "--weights", w, "--identity", "a.obj", "--pose", "b.obj",
                       "--from", "d", "--split", "train", "--out", "o"})
                .status,
            2);  // both modes
  EXPECT_EQ(smplsynth({"transfer", "--weights", w, "--from", "d", "--out", "o"}).status, 2);
  EXPECT_EQ(smplsynth({"transfer", "--variant", "unet", "--weights", w, "--identity", "a.obj",
                       "--pose", "b.obj", "--out", "o.obj"})
                .status,
            2);
}

TEST(TransferCli, BenchEndsWithTheFigures) {
  const Result r = smplsynth({"bench", "transfer", "--weights", transfer_fixture("small_maxpool.zip.pt"),
                              "--variant", "maxpool", "--vertices", "500", "--pose-vertices", "400",
                              "--batch", "1,3", "--threads", "1", "--seconds", "0"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("pairs_per_s_batch3="), std::string::npos) << r.out;
  const std::size_t at = r.out.rfind("seconds_per_pair=");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GT(std::stod(r.out.substr(at + 17)), 0.0);
  const std::size_t rss = r.out.rfind("peak_rss_mb=");
  ASSERT_NE(rss, std::string::npos);
  EXPECT_GT(std::stod(r.out.substr(rss + 12)), 0.0);
}

// Meshes of the default body (the skeleton method's model): an identity, another body's pose
// mesh, and the identity's shape in that pose, written as OBJ.
class SkeletonTransferCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const body::Model model = body::load_default_model();
    Eigen::VectorXf betas = Eigen::VectorXf::Zero(10), other = Eigen::VectorXf::Zero(10);
    betas << 1, -1, 0.5, 2, 0, 0, 1, -2, 0, 0;
    other = -betas;
    Eigen::VectorXf p1 = Eigen::VectorXf::Zero(72), p2 = Eigen::VectorXf::Zero(72);
    p1(3 * 18 + 1) = -0.8f;  // left elbow bent
    p1(3 * 4) = 0.6f;        // left knee
    p2(3 * 1) = -0.9f;       // left hip flexed
    p2(3 * 17 + 2) = 0.7f;   // right shoulder
    write(dir_ / "identity.obj", body::forward_body(model, betas, p1).vertices, model);
    write(dir_ / "pose.obj", body::forward_body(model, other, p2).vertices, model);
    target_ = body::forward_body(model, betas, p2).vertices;
    identity_ = body::forward_body(model, betas, p1).vertices;
  }
  static void write(const std::filesystem::path& path, const RowMatrixXf& vertices,
                    const body::Model& model) {
    io::write_mesh(path, {vertices, model.arrays().faces});
  }
  std::string path(std::string_view name) const { return (dir_ / name).string(); }
  ScratchDir dir_;
  RowMatrixXf target_, identity_;
};

TEST_F(SkeletonTransferCli, MovesTheIdentityIntoThePose) {
  const Result r =
      smplsynth({"transfer", "--method", "skeleton", "--identity", path("identity.obj"), "--pose",
                 path("pose.obj"), "--out", path("out.ply")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("with the skeleton oracle (the model's joints and weights; default body)"),
            std::string::npos)
      << r.out;
  const io::TriangleMesh out = io::read_mesh(dir_ / "out.ply");
  // PMD recomputed from the file: far closer to the target than the identity was.
  EXPECT_LT(transfer::pmd(out.vertices, target_), 0.05 * transfer::pmd(identity_, target_));
}

// The seed's C.1: the model fitted to both meshes, the identity bound by bone heat. On meshes the
// model made, the fit recovers the posed joints to float precision (the oracle's regressor on a
// posed mesh does not), so it lands as near the target as the oracle, within bone heat's error.
TEST_F(SkeletonTransferCli, SkeletonFitMovesTheIdentityIntoThePose) {
  const Result fit =
      smplsynth({"transfer", "--method", "skeleton-fit", "--identity", path("identity.obj"),
                 "--pose", path("pose.obj"), "--out", path("fit.ply")});
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_NE(fit.out.find("with the seed's C.1 (fitted skeletons, bone heat; default body)"),
            std::string::npos)
      << fit.out;
  ASSERT_EQ(smplsynth({"transfer", "--method", "skeleton", "--identity", path("identity.obj"),
                       "--pose", path("pose.obj"), "--out", path("oracle.ply")})
                .status,
            0);
  const double fitted = transfer::pmd(io::read_mesh(dir_ / "fit.ply").vertices, target_);
  const double oracle = transfer::pmd(io::read_mesh(dir_ / "oracle.ply").vertices, target_);
  std::cout << "PMD ×10⁴: skeleton-fit " << fitted * 1e4 << ", oracle " << oracle * 1e4
            << ", identity unchanged " << transfer::pmd(identity_, target_) * 1e4 << "\n";
  EXPECT_LT(fitted, 0.05 * transfer::pmd(identity_, target_));
  EXPECT_LT(fitted, 2 * oracle);
  EXPECT_EQ(smplsynth({"transfer", "--method", "skeleton-fit", "--weights", "w.pt", "--identity",
                       path("identity.obj"), "--pose", path("pose.obj"), "--out", path("o.obj")})
                .status,
            2);
}

TEST_F(SkeletonTransferCli, RefusesMeshesOutsideTheModelsTopology) {
  const io::TriangleMesh identity = io::read_mesh(dir_ / "identity.obj");
  io::write_mesh(dir_ / "small.obj", {identity.vertices.topRows(3000), FaceMatrix{{0, 1, 2}}});
  EXPECT_TRUE(
      fails_with(smplsynth({"transfer", "--method", "skeleton", "--identity", path("small.obj"),
                            "--pose", path("pose.obj"), "--out", path("out.obj")}),
                 1, {"small.obj", "3000 vertices, expected 6890"}));
  io::TriangleMesh rewired = identity;
  rewired.faces.row(0) << 0, 1, 5000;
  io::write_mesh(dir_ / "rewired.obj", rewired);
  EXPECT_TRUE(
      fails_with(smplsynth({"transfer", "--method", "skeleton", "--identity", path("identity.obj"),
                            "--pose", path("rewired.obj"), "--out", path("out.obj")}),
                 1, {"rewired.obj", "face 0 (0, 1, 5000)", "not one of the model's"}));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out.obj"));
  // Usage: the skeleton method takes no weights and no dataset; the network needs weights.
  EXPECT_EQ(smplsynth({"transfer", "--method", "skeleton", "--weights", "w.pt", "--identity",
                       path("identity.obj"), "--pose", path("pose.obj"), "--out", path("o.obj")})
                .status,
            2);
  EXPECT_EQ(smplsynth({"transfer", "--method", "skeleton", "--from", "d", "--split", "train",
                       "--out", path("o")})
                .status,
            2);
  EXPECT_EQ(smplsynth({"transfer", "--method", "bones", "--identity", path("identity.obj"),
                       "--pose", path("pose.obj"), "--out", path("o.obj")})
                .status,
            2);
}

TEST(BenchSkeleton, ReportsMillisecondsPerPair) {
  const Result r = smplsynth({"bench", "skeleton", "--seconds", "0.05"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t at = r.out.find("ms_per_pair=");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_GT(std::stod(r.out.substr(at + 12)), 0.0);
  EXPECT_NE(r.out.find("one thread"), std::string::npos) << r.out;
}

TEST(BenchSkeleton, ReportsTheSeedsC1StageByStageAndABatch) {
  const Result r = smplsynth({"bench", "skeleton", "--binding", "fitted", "--seconds", "0.05",
                              "--batch", "2", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  // Every stage of C.1 takes time (the oracle's binding stage is none), and the stages add up to
  // the pair.
  double stages = 0;
  for (const char* stage : {"  joints ", "  rotations ", "  binding ", "  skinning "}) {
    const std::size_t at = r.out.find(stage);
    ASSERT_NE(at, std::string::npos) << stage << "\n" << r.out;
    const double ms = std::stod(r.out.substr(at + std::string(stage).size()));
    EXPECT_GT(ms, 0.0) << stage;
    stages += ms;
  }
  const double pair = std::stod(r.out.substr(r.out.find("ms_per_pair=") + 12));
  EXPECT_NEAR(stages, pair, 0.01 * pair + 0.005);
  EXPECT_NE(r.out.find("batch:      2 pairs side by side in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("on 2 threads"), std::string::npos) << r.out;
  EXPECT_EQ(smplsynth({"bench", "skeleton", "--binding", "fit"}).status, 2);  // not a binding
}

}  // namespace
}  // namespace smplsynth::cli
