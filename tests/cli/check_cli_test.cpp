// `smplsynth check`, run in-process on a small dataset of the default body with the committed
// fixture networks (tests/data/transfer). Independent checks: the network's mean PMD equals what
// `smplsynth transfer --from` stores for the same split (another code path over the same
// triplets), the PNG headers have the sizes their cells imply, a report is complete (every
// table and key is there), and on --preset npt the skeleton baseline beats the identity left
// unchanged on every split.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "smplsynth/render/error_map.hpp"
#include "smplsynth/render/transfer_sheet.hpp"
#include "support/gltf_reader.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;

using smplsynth::testing::transfer_fixture;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// Width and height from a PNG's IHDR chunk (bytes 16–23, big-endian).
std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& path) {
  const std::string bytes = read_text(path);
  EXPECT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const auto be32 = [&](std::size_t at) {
    std::uint32_t value = 0;
    for (std::size_t k = 0; k < 4; ++k)
      value = value << 8 | static_cast<unsigned char>(bytes[at + k]);
    return value;
  };
  return {be32(16), be32(20)};
}

class CheckCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const Result made =
        smplsynth({"generate", "--out", data().string(), "--identities", "3", "--poses", "4",
                   "--triplets", "6", "--shard-size", "4", "--seed", "2", "--quiet"});
    ASSERT_EQ(made.status, 0) << made.err;
  }
  std::filesystem::path data() const { return dir.path() / "data"; }
  ScratchDir dir;
};

TEST_F(CheckCli, WritesACompleteReport) {
  const std::filesystem::path report = dir.path() / "report";
  const Result r =
      smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"), "--maxpool-weights",
                 transfer_fixture("small_maxpool.legacy.pt"), "--data", data().string(), "--split", "train",
                 "--report", report.string(), "--batch", "4"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string markdown = read_text(report / "check.md");
  EXPECT_EQ(r.out, markdown);  // what it prints is what it writes
  for (const char* fragment : {"| method | train |",
                               "| identity mesh unchanged |",
                               "| skeleton-driven (seed C.1) |",
                               "| skeleton oracle (the data's own joints and weights) |",
                               "| NPT maxpool (`",
                               "| **NPT original (`",
                               "## PMD conventions",
                               "| mean vertex error (mm) | scale-normalised PMD ×10⁴ |",
                               "| split | triplets | mean | median | 95th percentile | max |",
                               "| train | 6 |",
                               "Worst pairs:",
                               "## D.3 identities with details",
                               "| nose kept | belly kept | back kept |",
                               "fails: per-vertex mean error",
                               "| train | 1 |",
                               "![error map, front and back](error_map_train.png)",
                               "D.1 vertex-order invariance",
                               "| wrong-correspondence scale | ratio |",
                               "D.2 pose-mesh noise",
                               "σ = 0.5 cm",
                               "σ = 2 cm",
                               "![contact sheet](contact_sheet.png)"})
    EXPECT_NE(markdown.find(fragment), std::string::npos) << fragment << "\n" << markdown;

  const std::string json = read_text(report / "check.json");
  for (const char* key :
       {"\"format\": \"smplsynth-check\"", "\"baseline\"", "\"identity_unchanged\"", "\"skeleton\"",
        "\"median\"", "\"p95\"", "\"worst\"", "\"mean_vertex_error\"", "\"scaled_pmd\"",
        "\"detail\"", "\"survival\"", "\"error_map\"", "\"worst_parts\"", "\"invariance_max\"",
        "\"invariance_ratio\"", "\"follows_identity_order\"", "\"noise\"", "\"sigma\": 0.02"})
    EXPECT_NE(json.find(key), std::string::npos) << key;

  // Rows: the 2 best and the 2 worst pairs of the one split, 160×256 cells, 4 columns, each row
  // under its label's line, all under the header band of titles and legend; the error map: front
  // and back, 256×400 each, under its band; the PLY: the rest mesh with a colour per vertex.
  const auto band = static_cast<unsigned>(render::kLegendBandHeight);
  const auto label = static_cast<unsigned>(render::kRowLabelHeight);
  EXPECT_EQ(png_size(report / "contact_sheet.png"),
            std::make_pair(640u, band + 4 * (label + 256u)));
  EXPECT_EQ(png_size(report / "error_map_train.png"), std::make_pair(512u, band + 400u));
  EXPECT_EQ(io::read_mesh(report / "error_map_train.ply").vertices.rows(), 6890);
  EXPECT_NE(read_text(report / "error_map_train.ply").find("property uchar red"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(report / "check.md.partial"));

  // The network's mean, as `transfer --from` computes it for the same triplets.
  ASSERT_EQ(smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"), "--from",
                       data().string(), "--split", "train", "--out", (dir.path() / "pred").string(),
                       "--quiet"})
                .status,
            0);
  const double transfer_mean =
      io::hdf5::File::open(dir.path() / "pred" / "train.h5").root().real_attribute("pmd_mean");
  const Result as_json = smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"),
                                    "--data", data().string(), "--split", "train", "--json"});
  ASSERT_EQ(as_json.status, 0) << as_json.err;
  const std::string key = "\"network\": {\n        \"mean\": ";  // splits.train.network.mean
  const std::size_t at = as_json.out.find(key);
  ASSERT_NE(at, std::string::npos) << as_json.out;
  const double check_mean = std::stod(as_json.out.substr(at + key.size()));
  EXPECT_NEAR(check_mean, transfer_mean, 1e-9 * transfer_mean);
  EXPECT_EQ(as_json.out.find("\"baseline\""), std::string::npos);
}

TEST(CheckShippedWeights, BeatTheIdentityBaselineAsDocumented) {
  // weights/npt-default-body.pt (docs/weights.md) on the test splits of --preset npt (the train
  // split cut to 8 triplets; the test splits do not depend on it): it must move the identity
  // towards the target pose, scoring well below the identity left unchanged, and reach the
  // PMD ×10⁴ that docs/weights.md reports (6.85 seen, 7.63 unseen), below the seed's skeleton
  // baseline (27.4 / 31.1).
  if (smplsynth::testing::kAddressSanitizer)
    GTEST_SKIP() << "the shipped network on 144 triplets, D.1 and D.3 take over 300 s under ASan; "
                    "the release build (tools/dev.sh test's first stage) pins these figures";
  ScratchDir dir;
  const Result made = smplsynth({"generate", "--preset", "npt", "--triplets", "8", "--out",
                                 (dir / "npt").string(), "--quiet"});
  ASSERT_EQ(made.status, 0) << made.err;
  const std::filesystem::path weights = data_path("../../weights/npt-default-body.pt");
  const Result r = smplsynth({"check", "--weights", weights.string(), "--data",
                              (dir / "npt").string(), "--json", "--noise-cm", "0"});
  ASSERT_EQ(r.status, 0) << r.err;
  // splits.S.network.mean and splits.S.identity_unchanged.mean, m².
  const auto mean_of = [&](const std::string& split, const std::string& method) {
    const std::size_t at = r.out.find("\"" + method + "\"", r.out.find("\"" + split + "\": {"));
    EXPECT_NE(at, std::string::npos) << split << " " << method;
    return std::stod(r.out.substr(r.out.find("\"mean\": ", at) + 8));
  };
  const double documented[2] = {6.85e-4, 7.63e-4};
  int s = 0;
  for (const std::string split : {"test-seen", "test-unseen"}) {
    const double network = mean_of(split, "network");
    EXPECT_LT(network, 0.05 * mean_of(split, "identity_unchanged")) << split;
    EXPECT_NEAR(network, documented[s++], 0.01e-4) << split;
    // The skeleton baseline needs no training and beats the identity left unchanged.
    EXPECT_LT(mean_of(split, "skeleton"), 0.05 * mean_of(split, "identity_unchanged")) << split;
  }
}

TEST(CheckProtocol, LabelsEveryTableAndShowsItsPmdConvention) {
  // A dataset of FF-PTNet's splits: check's default is its test split, every table says the
  // protocol, and Table 4 is repeated in FF-PTNet's scale-normalised convention.
  if (smplsynth::testing::kAddressSanitizer)
    GTEST_SKIP() << "its 400 test triplets, each fitted twice for the seed's C.1 (and again for "
                    "D.3), pass 300 s under ASan; the release build runs it";
  ScratchDir dir;
  const std::string data = (dir.path() / "ff").string();
  ASSERT_EQ(smplsynth({"generate", "--protocol", "ff-ptnet", "--triplets", "2", "--shard-size",
                       "500", "--out", data, "--quiet"})
                .status,
            0);
  const std::filesystem::path report = dir.path() / "report";
  const Result r = smplsynth({"check", "--data", data, "--report", report.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* fragment :
       {"Protocol: `ff-ptnet`, the splits of FF-PTNet", "test (400 triplets)",
        "the seed's Table 4 · protocol `ff-ptnet`",
        "## Table 4 in FF-PTNet (arXiv 2305.14951)'s convention: scale-normalised PMD ×10⁴",
        "## PMD conventions · protocol `ff-ptnet`"})
    EXPECT_NE(r.out.find(fragment), std::string::npos) << fragment << "\n" << r.out;
  EXPECT_EQ(r.out.find("train ("), std::string::npos);  // the train split is not a test split
  const std::string json = read_text(report / "check.json");
  EXPECT_NE(json.find("\"pmd_convention\": \"scale-normalised\""), std::string::npos)
      << json.substr(0, 400);
}

// index.html: check.md's tables as HTML tables (every number of Table 4 in a cell), a histogram
// per split whose bars count every triplet once, the learning curve found beside the weights, and
// nothing that a page would fetch from elsewhere.
TEST_F(CheckCli, WritesAWebPageOfTheReport) {
  std::filesystem::create_directories(dir.path() / "run");
  std::filesystem::copy_file(transfer_fixture("small_original.zip.pt"), dir.path() / "run" / "model.pt");
  const std::filesystem::path report = dir.path() / "report";
  const std::vector<std::string> check{"check", "--weights", (dir.path() / "run" / "model.pt").string(),
                                       "--data", data().string(), "--split", "train", "--report",
                                       report.string(), "--detail-cm", "0,0", "--noise-cm", "0"};
  ASSERT_EQ(smplsynth(check).status, 0);
  std::string page = read_text(report / "index.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* absent : {"http:", "https:", "<link", "@import"})
    EXPECT_EQ(page.find(absent), std::string::npos) << absent;
  // Its only scripts are the viewer's data and files beside it (tests/python/test_check_page.py
  // runs them in a browser).
  for (std::size_t at = page.find("<script"); at != std::string::npos;
       at = page.find("<script", at + 1)) {
    const std::string tag = page.substr(at, page.find('>', at) - at);
    if (tag.find("application/json") != std::string::npos) continue;
    const std::size_t src = tag.find("src=\"viewer/");
    ASSERT_NE(src, std::string::npos) << tag;
    const std::string file = tag.substr(src + 5, tag.find('"', src + 5) - src - 5);
    EXPECT_TRUE(std::filesystem::is_regular_file(report / file)) << file;
  }
  // Table 4 of check.md, row by row: "| label | value |" → "<td class="num">value</td>".
  const std::string markdown = read_text(report / "check.md");
  const std::size_t table = markdown.find("| method | train |");
  ASSERT_NE(table, std::string::npos);
  std::istringstream rows(markdown.substr(table, markdown.find("\n\n", table) - table));
  std::string row;
  int values = 0;
  while (std::getline(rows, row)) {
    if (row.starts_with("| method") || row.starts_with("|---")) continue;
    const std::string value = row.substr(row.rfind("| ", row.size() - 3) + 2);
    EXPECT_NE(page.find("<td class=\"num\">" + value.substr(0, value.size() - 2) + "</td>"),
              std::string::npos)
        << row;
    ++values;
  }
  EXPECT_EQ(values, 4);  // identity unchanged, the seed's C.1, the network, the oracle
  // The histogram counts each of the split's 6 triplets once.
  int counted = 0;
  for (std::size_t at = page.find("data-count=\""); at != std::string::npos;
       at = page.find("data-count=\"", at + 1))
    counted += std::stoi(page.substr(at + 12));
  EXPECT_EQ(counted, 6);
  EXPECT_EQ(page.find("Learning curve"), std::string::npos);  // none beside the weights yet

  smplsynth::testing::write_bytes(dir.path() / "run" / "eval.csv",
                                  "step,seconds,pmd_train_x1e4\n100,1.0,50.0\n200,2.0,20.5\n");
  ASSERT_EQ(smplsynth(check).status, 0);
  page = read_text(report / "index.html");
  EXPECT_NE(page.find("Learning curve"), std::string::npos);
  EXPECT_NE(page.find("train: 20.50 at step 200"), std::string::npos);

  smplsynth::testing::write_bytes(dir.path() / "run" / "eval.csv",
                                  "step,seconds,pmd_train_x1e4\n100,1.0,fifty\n");
  EXPECT_TRUE(fails_with(smplsynth(check), 1, {"eval.csv:2", "expected numbers"}));
}

// The viewer's meshes: per split the worst, median and best triplets by the network's PMD and
// those named, four glTF binaries each, whose positions are the dataset's meshes (the identity's
// and the ground truth's, read back independently) and whose prediction carries error colours;
// and the error map's rest mesh.
TEST_F(CheckCli, WritesTheViewersMeshes) {
  const std::filesystem::path report = dir.path() / "report";
  const Result r = smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"),
                              "--data", data().string(), "--split", "train", "--report",
                              report.string(), "--detail-cm", "0,0", "--noise-cm", "0",
                              "--view-triplets", "train:4", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(r.out);
  const std::vector<double> pmd = json["splits"]["train"]["network"]["per_triplet"];
  std::vector<int> order(pmd.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return pmd[a] < pmd[b]; });
  std::set<int> expected{order.front(), order[(order.size() - 1) / 2], order.back(), 4};
  std::set<int> written;
  for (const auto& entry : std::filesystem::directory_iterator(report / "viewer" / "meshes")) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("train-") && name.ends_with("-identity.glb"))
      written.insert(std::stoi(name.substr(6)));
  }
  EXPECT_EQ(written, expected);
  const dataset::Triplet triplet = dataset::read_triplet(dataset::open_dataset_split(data(), "train"), 4);
  const auto positions = [&](const std::string& mesh) {
    const testing::GltfAsset asset = testing::read_gltf_asset(report / "viewer" / "meshes" / mesh);
    EXPECT_FALSE(asset.json.contains("skins"));
    EXPECT_FALSE(asset.json.contains("animations"));
    return std::make_pair(asset, testing::accessor_values(
        asset, asset.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()));
  };
  EXPECT_TRUE(positions("train-4-identity.glb").second.isApprox(triplet.identity, 1e-6f));
  EXPECT_TRUE(positions("train-4-target.glb").second.isApprox(triplet.target, 1e-6f));
  const auto [prediction, predicted] = positions("train-4-prediction.glb");
  ASSERT_EQ(predicted.rows(), triplet.target.rows());
  const nlohmann::json& attributes = prediction.json["meshes"][0]["primitives"][0]["attributes"];
  ASSERT_TRUE(attributes.contains("COLOR_0"));
  EXPECT_EQ(attributes.size(), 2u);  // POSITION, COLOR_0: no skin, no normals (the page's own)
  EXPECT_TRUE(std::filesystem::is_regular_file(report / "viewer" / "meshes" / "train-4.js"));
  EXPECT_TRUE(std::filesystem::is_regular_file(report / "viewer" / "meshes" /
                                               "error_maps-error_map_train.glb"));
  for (const char* file : {"three.min.js", "GLTFLoader.js", "OrbitControls.js", "viewer.js"})
    EXPECT_TRUE(std::filesystem::is_regular_file(report / "viewer" / file)) << file;
  EXPECT_NE(read_text(report / "viewer" / "README").find("MIT"), std::string::npos);
  const std::string page = read_text(report / "index.html");
  EXPECT_NE(page.find("train: named, sample 4"), std::string::npos);
}

// Without three.js installed the page is written without its viewer, saying so, as is stderr.
TEST_F(CheckCli, WithoutThreeJsThePageSaysItHasNoViewer) {
  const std::filesystem::path report = dir.path() / "report";
  setenv("SMPLSYNTH_VIEWER", (dir.path() / "no-viewer").c_str(), 1);
  const Result r = smplsynth({"check", "--data", data().string(), "--split", "train", "--report",
                              report.string(), "--detail-cm", "0,0"});
  unsetenv("SMPLSYNTH_VIEWER");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: three.js (Debian's libjs-three) was not installed"),
            std::string::npos) << r.err;
  const std::string page = read_text(report / "index.html");
  EXPECT_NE(page.find("so this report has no 3D viewer"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(report / "viewer"));
}

TEST_F(CheckCli, ViewTripletsAreChecked) {
  const std::vector<std::string> check{"check", "--data", data().string(), "--split", "train",
                                       "--view-triplets"};
  auto with = [&](const std::string& value) {
    std::vector<std::string> args = check;
    args.push_back(value);
    return smplsynth(args);
  };
  EXPECT_TRUE(fails_with(with("train"), 2, {"--view-triplets", "expected SPLIT:N"}));
  EXPECT_TRUE(fails_with(with("train:x"), 2, {"expected SPLIT:N"}));
  EXPECT_TRUE(fails_with(with("trian:1"), 1, {"--view-triplets", "unknown split 'trian'; expected train"}));
  EXPECT_TRUE(fails_with(with("train:6"), 1, {"train:6: the split has 6 triplets, rows 0 to 5"}));
}

TEST_F(CheckCli, WithoutWeightsReportsTheBaselines) {
  const std::filesystem::path report = dir.path() / "report";
  const Result r = smplsynth(
      {"check", "--data", data().string(), "--split", "train", "--report", report.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* fragment :
       {"Network: none", "| identity mesh unchanged |", "| skeleton-driven (seed C.1) |",
        "## D.3 identities with details", "Where skeleton-driven (seed C.1) fails"})
    EXPECT_NE(r.out.find(fragment), std::string::npos) << fragment << "\n" << r.out;
  for (const char* absent : {"NPT original", "NPT maxpool", "D.1", "D.2", "contact sheet"})
    EXPECT_EQ(r.out.find(absent), std::string::npos) << absent;
  EXPECT_TRUE(std::filesystem::exists(report / "error_map_train.png"));
  EXPECT_FALSE(std::filesystem::exists(report / "contact_sheet.png"));
}

TEST_F(CheckCli, TransfersIdentityMeshesWithoutGroundTruth) {
  // The default body's rest mesh, as a FAUST registration would come: the model's topology.
  const body::Model model = body::load_default_model();
  std::filesystem::create_directories(dir.path() / "meshes");
  io::write_mesh(dir.path() / "meshes" / "rest.obj",
                 {model.arrays().v_template, model.arrays().faces});
  smplsynth::testing::write_bytes(dir.path() / "meshes" / "notes.txt", "not a mesh");
  const std::filesystem::path report = dir.path() / "report";
  const Result r = smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"),
                              "--data", data().string(), "--split", "train", "--identity-meshes",
                              (dir.path() / "meshes").string(), "--report", report.string(),
                              "--sheet-pairs", "1", "--detail-cm", "0,0"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("## Identity meshes (D.3, no ground truth)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| `rest.obj` | train | 0 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("![identity meshes](identity_meshes.png)"), std::string::npos);
  // One mesh × one pose mesh: one row of four 160×256 cells.
  EXPECT_EQ(png_size(report / "identity_meshes.png"), std::make_pair(640u, 256u));
  // The viewer shows it too, as it was read: the identity's positions are the file's.
  const testing::GltfAsset identity =
      testing::read_gltf_asset(report / "viewer" / "meshes" / "identity_mesh-0-identity.glb");
  EXPECT_TRUE(testing::accessor_values(
                  identity, identity.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"])
                  .isApprox(model.arrays().v_template, 1e-6f));
  for (const char* mesh : {"pose", "network", "skeleton"})
    EXPECT_TRUE(std::filesystem::is_regular_file(report / "viewer" / "meshes" /
                                                 ("identity_mesh-0-" + std::string(mesh) + ".glb")));
  EXPECT_NE(read_text(report / "index.html").find("D.3 identity mesh rest.obj"), std::string::npos);

  // A mesh of another vertex count is refused, naming the count expected.
  io::write_mesh(dir.path() / "meshes" / "small.obj",
                 {model.arrays().v_template.topRows(100), FaceMatrix{{0, 1, 2}}});
  EXPECT_TRUE(fails_with(smplsynth({"check", "--data", data().string(), "--split", "train",
                                    "--identity-meshes", (dir.path() / "meshes").string()}),
                         1, {"small.obj", "100 vertices, expected 6890"}));
}

// The identity meshes are read one at a time (issue 32: a folder of many meshes was read whole
// before the first transfer), every one checked before any work; the sheet shows the first eight.
TEST_F(CheckCli, ManyIdentityMeshesAreStreamedAndTheSheetShowsTheFirstEight) {
  const body::Model model = body::load_default_model();
  const std::filesystem::path meshes = dir.path() / "meshes";
  std::filesystem::create_directories(meshes);
  for (int m = 0; m < 10; ++m) {
    RowMatrixXf moved = model.arrays().v_template;
    moved.col(1).array() += 0.01f * static_cast<float>(m);
    io::write_mesh(meshes / ("body" + std::to_string(m) + ".obj"), {moved, model.arrays().faces});
  }
  const std::filesystem::path report = dir.path() / "report";
  const std::vector<std::string> check{"check", "--data", data().string(), "--split", "train",
                                       "--identity-meshes", meshes.string(), "--report",
                                       report.string(), "--sheet-pairs", "1", "--detail-cm", "0,0"};
  const Result r = smplsynth(check);
  ASSERT_EQ(r.status, 0) << r.err;
  for (int m = 0; m < 10; ++m)
    EXPECT_NE(r.out.find("| `body" + std::to_string(m) + ".obj` | train | 0 |"), std::string::npos);
  EXPECT_NE(r.out.find("; rows: the first 8 of the 10 meshes."), std::string::npos) << r.out;
  EXPECT_EQ(png_size(report / "identity_meshes.png"), std::make_pair(640u, 8u * 256u));

  // The last mesh in name order is bad: refused before the check begins, so no report is written.
  std::filesystem::remove_all(report);
  io::write_mesh(meshes / "zz.obj", {model.arrays().v_template.topRows(100), FaceMatrix{{0, 1, 2}}});
  EXPECT_TRUE(fails_with(smplsynth(check), 1, {"zz.obj", "100 vertices, expected 6890"}));
  EXPECT_FALSE(std::filesystem::exists(report));
}

// A FIFO or a link to nothing named like a mesh is refused, naming it: it had been skipped
// without a word, so the check ran on fewer meshes than the folder shows.
TEST_F(CheckCli, AMeshNameThatIsNoRegularFileIsRefused) {
  const body::Model model = body::load_default_model();
  const std::filesystem::path meshes = dir.path() / "meshes";
  std::filesystem::create_directories(meshes);
  io::write_mesh(meshes / "rest.obj", {model.arrays().v_template, model.arrays().faces});
  const std::vector<std::string> check{
      "check", "--data", data().string(), "--split", "train", "--identity-meshes", meshes.string()};
  ASSERT_EQ(mkfifo((meshes / "fifo.obj").c_str(), 0644), 0);
  EXPECT_TRUE(fails_with(smplsynth(check), 1, {"fifo.obj", "not a regular file"}));
  std::filesystem::remove(meshes / "fifo.obj");
  std::filesystem::create_symlink(meshes / "gone.off", meshes / "dangling.ply");
  EXPECT_TRUE(fails_with(smplsynth(check), 1, {"dangling.ply", "a link to nothing"}));
  std::filesystem::remove(meshes / "dangling.ply");
  EXPECT_EQ(smplsynth(check).status, 0);
}

TEST_F(CheckCli, NamesWhatIsWrong) {
  EXPECT_TRUE(fails_with(smplsynth({"check", "--data", data().string(), "--split", "train",
                                    "--model", data_path("tiny_model.npz").string()}),
                         1, {"tiny_model.npz", "not the model of", "pass that model as --model"}));
  EXPECT_TRUE(fails_with(smplsynth({"check", "--data", data().string(), "--split", "train",
                                    "--identity-meshes", (dir.path() / "none").string()}),
                         1, {"none", "expected a folder of .obj, .ply or .off meshes"}));
  EXPECT_EQ(smplsynth({"check", "--data", data().string(), "--detail-cm", "2,1"}).status, 2);
  EXPECT_TRUE(fails_with(smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"),
                                    "--data", data().string()}),
                         1, {"--split: the dataset has no split but train"}));
  EXPECT_TRUE(fails_with(smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"),
                                    "--data", data().string(), "--split", "test-seen"}),
                         1, {"dataset.h5: unknown split 'test-seen'; expected train"}));
  EXPECT_TRUE(fails_with(smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"),
                                    "--data", dir.path().string(), "--split", "train"}),
                         1, {"no dataset.h5"}));
  EXPECT_TRUE(fails_with(smplsynth({"check", "--weights", (dir.path() / "none.pt").string(),
                                    "--data", data().string(), "--split", "train"}),
                         1, {"none.pt"}));
  EXPECT_TRUE(
      fails_with(smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"), "--data",
                            data().string(), "--split", "train", "--noise-cm", "1,-1"}),
                 2, {"--noise-cm"}));
  smplsynth::testing::write_bytes(dir.path() / "file", "x");
  EXPECT_TRUE(fails_with(
      smplsynth({"check", "--weights", transfer_fixture("small_original.zip.pt"), "--data", data().string(),
                 "--split", "train", "--report", (dir.path() / "file").string()}),
      1, {"cannot create the report folder"}));
}

}  // namespace
}  // namespace smplsynth::cli
