// The `smplsynth` command, run in-process exactly as main() runs it.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/ranges/shipped.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;

TEST(Cli, ModelInfoDescribesTheFile) {
  const std::string file = data_path("tiny_model_py2.pkl").string();
  const Result r = smplsynth({"model", "info", file});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vertices:    42"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("faces:       80"), std::string::npos);
  EXPECT_NE(r.out.find("betas:       10"), std::string::npos);
  EXPECT_NE(r.out.find("present (207 pose features)"), std::string::npos);
  EXPECT_NE(r.out.find("18  left_elbow       parent 16  (left_shoulder)"), std::string::npos);
  EXPECT_NE(r.out.find("sha256:      " + sha256_file(file)), std::string::npos);
  EXPECT_NE(r.out.find("pkl (Python pickle)"), std::string::npos);
}

TEST(Cli, ConvertAgreesBitForBitAcrossFormats) {
  ScratchDir dir;
  ASSERT_EQ(smplsynth({"model", "convert", data_path("tiny_model_py2.pkl").string(),
                       (dir / "a.npz").string()})
                .status,
            0);
  ASSERT_EQ(smplsynth({"model", "convert", data_path("tiny_model.npz").string(),
                       (dir / "b.npz").string(), "--quiet"})
                .status,
            0);
  EXPECT_EQ(io::read_file_bytes(dir / "a.npz"), io::read_file_bytes(dir / "b.npz"));
  const Result info = smplsynth({"model", "info", (dir / "a.npz").string()});
  EXPECT_NE(info.out.find("npz (numpy zip archive)"), std::string::npos);
}

TEST(Cli, ForwardWritesVerticesJointsAndFaces) {
  ScratchDir dir;
  const std::string params = data_path("tiny_forward_ref.npz").string();
  for (const char* model : {"tiny_model_py2.pkl", "tiny_model.npz"}) {
    const Result r = smplsynth({"forward", "--model", data_path(model).string(), "--params", params,
                                "--out", (dir / (std::string(model) + ".out.npz")).string()});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(io::read_file_bytes(dir / "tiny_model_py2.pkl.out.npz"),
            io::read_file_bytes(dir / "tiny_model.npz.out.npz"));
  const io::NpzArrays out = io::read_npz(dir / "tiny_model.npz.out.npz");
  const io::NpzArrays ref = io::read_npz(params);
  EXPECT_EQ(out.at("vertices").shape, (std::vector<std::int64_t>{6, 42, 3}));
  EXPECT_EQ(out.at("vertices").dtype, io::DType::kFloat32);
  EXPECT_EQ(out.at("joints").shape, (std::vector<std::int64_t>{6, 24, 3}));
  EXPECT_EQ(out.at("faces").shape, (std::vector<std::int64_t>{80, 3}));
  const auto got = io::to_c_order<double>(out.at("vertices"), "");
  const auto want = io::to_c_order<double>(ref.at("vertices"), "");
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_NEAR(got[i], want[i], 1e-5) << i;
}

// forward streams its bodies to the archive a chunk at a time; the chunks join into what one
// batch of all of them gives (the forward pass is batch-independent bit for bit).
TEST(Cli, ForwardStreamsManyBodiesInChunksThatJoinUp) {
  ScratchDir dir;
  constexpr int B = 150;  // more than two chunks, the last one partial
  RowMatrixXf betas(B, 10), pose(B, 72), transl(B, 3);
  for (int b = 0; b < B; ++b) {
    for (int k = 0; k < 10; ++k)
      betas(b, k) = std::sin(0.3f * static_cast<float>(b + 7 * k));
    for (int k = 0; k < 72; ++k)
      pose(b, k) = 0.4f * std::cos(0.11f * static_cast<float>(b * 72 + k));
    for (int k = 0; k < 3; ++k)
      transl(b, k) = 0.01f * static_cast<float>(b - k);
  }
  io::NpzArrays params;
  params["betas"] = io::make_ndarray<float>(std::span(betas.data(), betas.size()), {B, 10});
  params["pose"] = io::make_ndarray<float>(std::span(pose.data(), pose.size()), {B, 72});
  params["transl"] = io::make_ndarray<float>(std::span(transl.data(), transl.size()), {B, 3});
  io::write_npz(dir / "p.npz", params);
  const std::string model = data_path("tiny_model.npz").string();
  const Result r = smplsynth({"forward", "--model", model, "--params", (dir / "p.npz").string(),
                              "--out", (dir / "o.npz").string(), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;

  const body::BodyBatch all = body::forward_batch(body::load_model(model), betas, pose, transl);
  const io::NpzArrays out = io::read_npz(dir / "o.npz");
  EXPECT_EQ(io::to_c_order<float>(out.at("vertices"), ""),
            std::vector<float>(all.vertices.data(), all.vertices.data() + all.vertices.size()));
  EXPECT_EQ(io::to_c_order<float>(out.at("joints"), ""),
            std::vector<float>(all.joints.data(), all.joints.data() + all.joints.size()));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 2);  // p.npz and o.npz: no spool file is left behind
}

// No command writes over one of its inputs, whatever name the output is given; the input keeps
// its bytes.
TEST(Cli, NoCommandWritesOverItsInput) {
  ScratchDir dir;
  const std::filesystem::path params = dir / "p.npz", model = dir / "m.npz", table = dir / "t.toml";
  std::filesystem::copy_file(data_path("tiny_forward_ref.npz"), params);
  std::filesystem::copy_file(data_path("tiny_model.npz"), model);
  testing::write_bytes(table, testing::read_text(ranges::shipped_tables_dir() / "npt-code.toml"));
  const std::string dot_params = (dir.path() / "." / "p.npz").string();
  const std::vector<std::vector<std::string>> commands = {
      {"forward", "--model", model.string(), "--params", params.string(), "--out", dot_params},
      {"forward", "--model", model.string(), "--params", params.string(), "--out", model.string()},
      {"model", "convert", model.string(), model.string()},
      {"ranges", "sample", "--ranges", table.string(), "--count", "2", "--seed", "0", "--out",
       table.string()},
      {"ranges", "clamp", "--ranges", "npt-code", "--in", params.string(), "--out", dot_params}};
  const auto before = testing::file_digests(dir.path());
  for (const auto& command : commands) {
    const Result r = smplsynth(command);
    EXPECT_EQ(r.status, 1) << command[0] << " " << command[1];
    EXPECT_NE(r.err.find(" is the input "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("; choose another file"), std::string::npos) << r.err;
  }
  EXPECT_EQ(testing::file_digests(dir.path()), before);
}

TEST(Cli, TheDefaultBodyIsUsedWhenNoModelIsGiven) {
  const Result info = smplsynth({"model", "info"});
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("(the default body: no --model given)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("vertices:    6890"), std::string::npos);
  ScratchDir dir;
  const Result posed = smplsynth({"forward", "--params", data_path("tiny_forward_ref.npz").string(),
                                  "--out", (dir / "o.npz").string(), "--quiet"});
  ASSERT_EQ(posed.status, 0) << posed.err;
  EXPECT_TRUE(posed.out.empty());
  EXPECT_EQ(io::read_npz(dir / "o.npz").at("vertices").shape,
            (std::vector<std::int64_t>{6, 6890, 3}));
}

TEST(Cli, ForwardRejectsBadParameters) {
  ScratchDir dir;
  io::NpzArrays params = io::read_npz(data_path("tiny_forward_ref.npz"));
  params.erase("pose");
  io::write_npz(dir / "p.npz", params);
  const Result r =
      smplsynth({"forward", "--model", data_path("tiny_model.npz").string(), "--params",
                 (dir / "p.npz").string(), "--out", (dir / "o.npz").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("smplsynth: error: "), std::string::npos);
  EXPECT_NE(r.err.find("p.npz: missing key 'pose'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.npz"));
}

TEST(Cli, MistypedSubcommandGetsASuggestionAndUsageStatus) {
  const Result r = smplsynth({"frward", "--model", "m.npz"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("did you mean 'forward'?"), std::string::npos) << r.err;
  const Result nested = smplsynth({"model", "inf", "x"});
  EXPECT_EQ(nested.status, 2);
  EXPECT_NE(nested.err.find("did you mean 'info'?"), std::string::npos) << nested.err;
  EXPECT_EQ(smplsynth({}).status, 2);
}

// Every option that names an enum value (layout, compression, variant, method, projection) is
// checked by the enum's own table: a usage error listing the names, with the closest one.
TEST(Cli, MistypedEnumValuesGetTheNamesAndASuggestion) {
  testing::ScratchDir dir;
  const Result layout = smplsynth({"generate", "--out", (dir / "d").string(), "--layout", "h55"});
  EXPECT_EQ(layout.status, 2);
  EXPECT_NE(layout.err.find("--layout"), std::string::npos) << layout.err;
  EXPECT_NE(layout.err.find("unknown value 'h55'; expected h5, npt-obj or ply-tree; did you mean 'h5'?"),
            std::string::npos)
      << layout.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "d"));
  const Result compression =
      smplsynth({"generate", "--out", (dir / "d").string(), "--compression", "gzp"});
  EXPECT_EQ(compression.status, 2);
  EXPECT_NE(compression.err.find("did you mean 'gzip'?"), std::string::npos) << compression.err;
  const Result method = smplsynth({"render", "--out", (dir / "r").string(), "--method", "embre"});
  EXPECT_EQ(method.status, 2);
  EXPECT_NE(method.err.find("expected raster or embree; did you mean 'embree'?"),
            std::string::npos)
      << method.err;
  const Result camera = smplsynth({"render", "--out", (dir / "r").string(), "--camera", "frnt"});
  EXPECT_NE(camera.status, 0);
  EXPECT_NE(camera.err.find("--camera: unknown value 'frnt'"), std::string::npos) << camera.err;
  EXPECT_NE(camera.err.find("did you mean 'front'?"), std::string::npos) << camera.err;
}

// A thread count the OpenMP runtime cannot honour is a usage error before anything is written.
TEST(Cli, ThreadCountsOutsideTheRangeAreUsageErrors) {
  testing::ScratchDir dir;
  for (const char* threads : {"-1", "2000", "100000"}) {
    const Result r = smplsynth({"generate", "--out", (dir / "d").string(), "--threads", threads});
    EXPECT_EQ(r.status, 2) << threads;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "d")) << threads;
  }
  EXPECT_EQ(smplsynth({"ranges", "sample", "--ranges", "npt-code", "--count", "1", "--seed", "1",
                       "--out", (dir / "p.npz").string(), "--threads", "-3"})
                .status,
            2);
  EXPECT_TRUE(testing::throws_error_with([] { resolve_thread_count(-1); },
                                         {"threads", "expected 0 (all cores) to 1024, got -1"}));
  EXPECT_TRUE(testing::throws_error_with([] { set_thread_count(kMaxThreads + 1); },
                                         {"threads", "got 1025"}));
  EXPECT_GE(resolve_thread_count(0), 1);
}

TEST(Cli, CountsBelowOneAreUsageErrorsBeforeAnythingIsWritten) {
  // --triplets -1 once wrote the default 1000 triplets, --shard-size 0 exited 1 (issue 20).
  testing::ScratchDir dir;
  for (const char* option : {"--identities", "--poses", "--triplets", "--shard-size"}) {
    for (const char* value : {"-1", "0"}) {
      const Result r = smplsynth({"generate", "--out", (dir / "d").string(), option, value});
      EXPECT_EQ(r.status, 2) << option << " " << value;
      EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
      EXPECT_FALSE(std::filesystem::exists(dir / "d")) << option << " " << value;
    }
  }
}

TEST(Cli, ForwardRefusesNonFiniteParameters) {
  testing::ScratchDir dir;
  const auto params = dir / "p.npz";
  std::vector<float> pose(72, 0.1f), betas(10, 0.0f);
  pose[40] = std::numeric_limits<float>::quiet_NaN();
  io::write_npz(params, {{"pose", io::make_ndarray<float>(pose, {1, 72})},
                         {"betas", io::make_ndarray<float>(betas, {1, 10})}});
  const Result r =
      smplsynth({"forward", "--params", params.string(), "--out", (dir / "o.npz").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("p.npz: pose: row 0, column 40: expected a finite number, got NaN"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.npz"));
}

TEST(Cli, MissingFileIsAFailureNamingIt) {
  const Result r = smplsynth({"model", "info", "/nonexistent/model.pkl"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("smplsynth: error: /nonexistent/model.pkl: no such file"), std::string::npos)
      << r.err;
}

TEST(Cli, BenchLbsEndsWithTheFigure) {
  const Result r = smplsynth({"bench", "lbs", "--model", data_path("tiny_model.npz").string(),
                              "--batch", "4", "--threads", "1", "--seconds", "0.05"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t at = r.out.rfind("bodies_per_s=");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GT(std::stoll(r.out.substr(at + 13)), 0);
  EXPECT_EQ(r.out.back(), '\n');
}

TEST(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(smplsynth({"--help"}).status, 0);
  EXPECT_NE(smplsynth({"--version"}).out.find("smplsynth 0.1.0"), std::string::npos);
}

}  // namespace
}  // namespace smplsynth::cli
