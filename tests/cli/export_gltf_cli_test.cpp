// `smplsynth export --format gltf|glb`, run in-process; each file is read back by the tests' own
// reader (support/gltf_reader.hpp) and skinned from its own data, keyframe by keyframe, then
// compared with the forward pass: within 1 mm everywhere (the pose correctives ride as morph
// targets), the truncation count against an independent one, the parts, the triplet's three
// files, and refusals.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <regex>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/random_model.hpp"
#include "smplsynth/body/vertex_parts.hpp"
#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/io/base64.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "support/gltf_reader.hpp"
#include "support/test_data.hpp"
#include "support/tiny_datasets.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::GltfAsset;
using smplsynth::testing::ScratchDir;

// B poses of one shape: small random rotations (up to ±0.6 rad a component) and translations.
struct Poses {
  Eigen::VectorXf betas;  // K
  RowMatrixXf pose;       // B×72
  RowMatrixXf transl;     // B×3
};

Poses random_poses(int B, int K, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<float> angle(-0.6f, 0.6f), shape(-2.0f, 2.0f);
  Poses poses{Eigen::VectorXf(K), RowMatrixXf(B, 72), RowMatrixXf(B, 3)};
  for (int k = 0; k < K; ++k)
    poses.betas[k] = shape(generator);
  for (int b = 0; b < B; ++b) {
    for (int c = 0; c < 72; ++c)
      poses.pose(b, c) = angle(generator);
    for (int c = 0; c < 3; ++c)
      poses.transl(b, c) = angle(generator);
  }
  return poses;
}

std::filesystem::path write_params(const std::filesystem::path& path, const Poses& poses) {
  const Eigen::Index B = poses.pose.rows(), K = poses.betas.size();
  const RowMatrixXf betas = poses.betas.transpose().replicate(B, 1);
  io::write_npz(
      path,
      {{"betas", io::make_ndarray<float>(std::span(betas.data(), betas.size()), {B, K})},
       {"pose", io::make_ndarray<float>(std::span(poses.pose.data(), poses.pose.size()), {B, 72})},
       {"transl",
        io::make_ndarray<float>(std::span(poses.transl.data(), poses.transl.size()), {B, 3})}});
  return path;
}

float max_distance(const RowMatrixXf& a, const RowMatrixXf& b) {
  return (a - b).rowwise().norm().maxCoeff();
}

// Keyframe k of the file against the forward pass of pose k: the largest vertex distance.
float keyframe_error(const GltfAsset& asset, const body::Model& model, const Poses& poses, int k) {
  const body::Body expected = body::forward_body(model, poses.betas, poses.pose.row(k).transpose(),
                                                 poses.transl.row(k).transpose());
  return max_distance(testing::skin_keyframe(asset, k), expected.vertices);
}

// The count the summary line reports ("move N of V vertices").
std::int64_t reported_truncation(const std::string& out) {
  std::smatch match;
  EXPECT_TRUE(std::regex_search(out, match, std::regex("move (\\d+) of \\d+ vertices"))) << out;
  return match.empty() ? -1 : std::stoll(match[1]);
}

TEST(ExportGltfCli, ParameterFileIsOneAnimationWithinAMillimetreOfForward) {
  ScratchDir dir;
  const Poses poses = random_poses(4, 10, 7);
  const auto params = write_params(dir / "walk.npz", poses);
  const body::Model model = body::load_default_model();
  for (const char* format : {"glb", "gltf"}) {
    const Result result = smplsynth({"export", "--params", params.string(), "--format", format,
                                     "--color", "parts", "--out", (dir / "out").string()});
    ASSERT_EQ(result.status, 0) << result.err;
    EXPECT_NE(result.out.find("4 keyframes; no pose correctives"), std::string::npos) << result.out;
    const GltfAsset asset = testing::read_gltf_asset(dir / "out" / (std::string("walk.") + format));
    ASSERT_FALSE(asset.json.is_null());
    EXPECT_EQ(asset.json["nodes"].size(), 25u) << "24 joints and the mesh";
    EXPECT_EQ(asset.json["skins"][0]["joints"].size(), 24u);
    EXPECT_EQ(asset.json["nodes"][0]["name"], "pelvis");
    const auto& animation = asset.json["animations"][0];
    EXPECT_EQ(animation["channels"].size(), 25u) << "24 rotations and the root's translation";
    const RowMatrixXf times = testing::accessor_values(asset, animation["samplers"][0]["input"]);
    ASSERT_EQ(times.rows(), 4);
    EXPECT_FLOAT_EQ(times(3, 0), 0.1f) << "30 keyframes a second";
    for (int k = 0; k < 4; ++k)
      EXPECT_LT(keyframe_error(asset, model, poses, k), 1e-5f) << k;

    const auto& attributes = asset.json["meshes"][0]["primitives"][0]["attributes"];
    const RowMatrixXf weights = testing::accessor_values(asset, attributes["WEIGHTS_0"]);
    EXPECT_LT((weights.rowwise().sum().array() - 1).abs().maxCoeff(), 1e-6f);
    const RowMatrixXf parts = testing::accessor_values(asset, attributes["_PART"]);
    const std::vector<std::int32_t> expected = body::vertex_parts(model.arrays().weights);
    for (Eigen::Index v = 0; v < parts.rows(); ++v)
      ASSERT_EQ(parts(v, 0), float(expected[v])) << v;
    EXPECT_TRUE(attributes.contains("COLOR_0"));
    EXPECT_EQ(reported_truncation(result.out), 0) << "the default body has 4 weights at most";
  }
}

// A model with pose correctives (the tiny fixture): one morph target per keyframe, weighted 1 at
// its own keyframe, brings the file back within 1 mm of forward; without them the error is the
// correctives' size.
TEST(ExportGltfCli, PoseCorrectivesAreMorphTargetsPerKeyframe) {
  ScratchDir dir;
  const Poses poses = random_poses(3, 10, 11);
  const auto params = write_params(dir / "p.npz", poses);
  const std::string model_file = data_path("tiny_model.npz").string();
  const body::Model model = body::load_model(model_file);
  const Result result = smplsynth({"export", "--params", params.string(), "--model", model_file,
                                   "--format", "glb", "--out", (dir / "out").string()});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("pose correctives as one morph target per keyframe"),
            std::string::npos);
  GltfAsset asset = testing::read_gltf_asset(dir / "out" / "p.glb");
  EXPECT_EQ(asset.json["meshes"][0]["primitives"][0]["targets"].size(), 3u);
  float without = 0;
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(keyframe_error(asset, model, poses, k), 1e-3f) << k;
  // The same file with its morph targets removed: plain skinning, no correctives.
  asset.json["meshes"][0]["primitives"][0].erase("targets");
  for (int k = 0; k < 3; ++k)
    without = std::max(without, keyframe_error(asset, model, poses, k));
  EXPECT_GT(without, 1e-3f) << "the fixture's correctives are larger than a millimetre";
  std::cout << "tiny model: plain skinning without the correctives is off by up to "
            << without * 1e3 << " mm\n";
}

// A random model with 8 weights a vertex, cut to its four largest (renormalised) on the first
// half of the vertices: the file keeps those exactly, so only the second half can move.
body::Model half_truncated_model(int V) {
  body::ModelArrays arrays =
      body::make_random_model({.vertices = V, .weights_per_vertex = 8}).arrays();
  std::vector<Eigen::Triplet<float>> kept;
  for (int v = 0; v < V; ++v) {
    std::vector<std::pair<float, int>> row;
    for (SparseRowMatrixXf::InnerIterator it(arrays.weights, v); it; ++it)
      row.push_back({it.value(), int(it.col())});
    std::sort(row.rbegin(), row.rend());
    if (v < V / 2) row.resize(std::min<std::size_t>(row.size(), 4));
    float sum = 0;
    for (const auto& [w, j] : row) sum += w;
    for (const auto& [w, j] : row) kept.emplace_back(v, j, w / sum);
  }
  arrays.weights.setFromTriplets(kept.begin(), kept.end());
  return body::Model(std::move(arrays), "half-truncated random model");
}

// The summary's count of vertices that the four weights move by more than 1 mm equals the count
// of vertices where the file's skinning departs from forward by more than 1 mm in some keyframe,
// and none of them is among the vertices that had four weights already.
TEST(ExportGltfCli, TruncationCountMatchesAnIndependentCount) {
  ScratchDir dir;
  constexpr int V = 400;
  const body::Model model = half_truncated_model(V);
  body::save_model_npz(model, dir / "random.npz");
  const Poses poses = random_poses(3, 10, 5);
  const auto params = write_params(dir / "p.npz", poses);
  const Result result =
      smplsynth({"export", "--params", params.string(), "--model", (dir / "random.npz").string(),
                 "--format", "glb", "--out", (dir / "out").string()});
  ASSERT_EQ(result.status, 0) << result.err;
  const GltfAsset asset = testing::read_gltf_asset(dir / "out" / "p.glb");
  std::vector<bool> moved(V, false);
  for (int k = 0; k < 3; ++k) {
    const RowMatrixXf expected =
        body::forward_body(model, poses.betas, poses.pose.row(k).transpose(),
                           poses.transl.row(k).transpose())
            .vertices;
    const Eigen::VectorXf distance = (testing::skin_keyframe(asset, k) - expected).rowwise().norm();
    for (int v = 0; v < V; ++v)
      moved[v] = moved[v] || distance[v] > 1e-3f;
  }
  EXPECT_EQ(std::count(moved.begin(), moved.begin() + V / 2, true), 0);
  const std::int64_t count = std::count(moved.begin(), moved.end(), true);
  EXPECT_GT(count, 0);
  EXPECT_EQ(reported_truncation(result.out), count);
  std::cout << "random model, 8 weights on half the vertices: " << count << " of " << V
            << " vertices moved > 1 mm\n";
}

// The tiny model's dataset: its meshes carry pose correctives, which the morph targets restore.
TEST(ExportGltfCli, DatasetTripletIsThreeOneKeyframeFiles) {
  ScratchDir dir;
  const auto data = dir / "data";
  testing::generate_tiny(testing::tiny_plan({.shuffle_vertices = true}), data);
  const Result result = smplsynth({"export", "--from", data.string(), "--split", "train", "--index",
                                   "1", "--model", data_path("tiny_model.npz").string(), "--format",
                                   "gltf", "--out", (dir / "out").string()});
  ASSERT_EQ(result.status, 0) << result.err;
  const dataset::Triplet triplet =
      dataset::read_triplet(dataset::open_dataset_split(data, "train"), 1);
  for (const auto& [role, stored] :
       {std::pair{"identity", &triplet.identity}, std::pair{"pose", &triplet.pose},
        std::pair{"target", &triplet.target}}) {
    const GltfAsset asset =
        testing::read_gltf_asset(dir / "out" / (std::string("train-000001-") + role + ".gltf"));
    EXPECT_LT(max_distance(testing::skin_keyframe(asset, 0), *stored), 1e-4f) << role;
  }
}

TEST(ExportGltfCli, Refusals) {
  ScratchDir dir;
  Poses poses = random_poses(2, 10, 3);
  const auto params = write_params(dir / "p.npz", poses);
  RowMatrixXf two_shapes = RowMatrixXf::Zero(2, 10);
  two_shapes(1, 0) = 1;
  io::write_npz(dir / "shapes.npz",
                {{"betas", io::make_ndarray<float>(std::span(two_shapes.data(), 20), {2, 10})},
                 {"pose", io::make_ndarray<float>(std::span(poses.pose.data(), 144), {2, 72})}});
  EXPECT_TRUE(fails_with(smplsynth({"export", "--params", (dir / "shapes.npz").string(), "--format",
                                    "glb", "--out", dir.path().string()}),
                         1, {"shapes.npz: betas: row 1 differs from row 0"}));
  EXPECT_TRUE(fails_with(smplsynth({"export", data_path("tiny_model.npz").string(), "--format",
                                    "glb", "--out", dir.path().string()}),
                         2, {}))
      << "export takes no mesh files";
  EXPECT_TRUE(fails_with(
      smplsynth({"export", "--from", (dir / "data").string(), "--split", "train", "--index", "0",
                 "--weights", "w.pt", "--format", "glb", "--out", dir.path().string()}),
      1, {"--weights: the prediction is a mesh without body parameters"}));
}

// --viewer: beside NAME.glb, NAME.html and NAME.glb.js (the file's bytes as base64), the scripts in
// viewer/ (the browser test, export_player_browser, plays the page); without three.js, the .glb
// alone and one line saying so.
TEST(ExportGltfCli, ViewerPageBesideTheGlb) {
  ScratchDir dir;
  const auto params = write_params(dir / "walk.npz", random_poses(3, 10, 5));
  const auto out = dir / "out";
  const Result result = smplsynth({"export", "--params", params.string(), "--format", "glb",
                                   "--viewer", "--out", out.string()});
  ASSERT_EQ(result.status, 0) << result.err;
  if (!std::filesystem::exists(out / "viewer"))
    GTEST_SKIP() << "smplsynth was built without three.js: " << result.err;
  const auto text = [](const std::filesystem::path& path) {
    const std::vector<std::byte> bytes = io::read_file_bytes(path);
    return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  };
  EXPECT_NE(text(out / "walk.glb.js").find(io::base64(io::read_file_bytes(out / "walk.glb"))),
            std::string::npos);
  const std::string page = text(out / "walk.html");
  for (const char* script : {"viewer/three.min.js", "viewer/GLTFLoader.js",
                             "viewer/OrbitControls.js", "walk.glb.js", "viewer/player.js"}) {
    EXPECT_NE(page.find(std::string("<script src=\"") + script + "\">"), std::string::npos)
        << script;
    EXPECT_TRUE(std::filesystem::is_regular_file(out / script)) << script;
  }
  EXPECT_NE(result.out.find("walk.html"), std::string::npos) << result.out;

  setenv("SMPLSYNTH_VIEWER", (dir / "no-viewer").c_str(), 1);
  const Result alone = smplsynth({"export", "--params", params.string(), "--format", "glb",
                                  "--viewer", "--out", (dir / "alone").string()});
  unsetenv("SMPLSYNTH_VIEWER");
  ASSERT_EQ(alone.status, 0) << alone.err;
  EXPECT_NE(alone.err.find("warning: no viewer page: three.js"), std::string::npos) << alone.err;
  EXPECT_EQ(std::count(alone.err.begin(), alone.err.end(), '\n'), 1) << alone.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "alone" / "walk.glb"));
  EXPECT_FALSE(std::filesystem::exists(dir / "alone" / "walk.html"));
  EXPECT_TRUE(fails_with(smplsynth({"export", "--params", params.string(), "--format", "gltf",
                                    "--viewer", "--out", out.string()}),
                         1,
                         {"--viewer: writes a page that plays a .glb file; needs --format glb"}));
}

}  // namespace
}  // namespace smplsynth::cli
