// The animal benchmark's inputs and outputs: identities from SMAL's data file (generate
// --smal-data) and the ply-tree layout 3D-CoreNet's animal loaders read.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/run_smplsynth.hpp"
#include "cli/small_plan.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/smal_data.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/mesh_tree.hpp"
#include "smplsynth/dataset/protocol.hpp"
#include "smplsynth/dataset/shard_reader.hpp"
#include "smplsynth/io/exr_file.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "support/pickle_bytes.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using testing::data_path;
using testing::ScratchDir;
namespace fs = std::filesystem;

std::vector<std::string> smal_with(const fs::path& out, const fs::path& data) {
  return {"generate", "--preset", "smal", "--model", "default-animal", "--smal-data",
          data.string(), "--triplets", "4", "--out", out.string(), "--quiet"};
}

TEST(GenerateSmalData, TheIdentitiesAreTheDataFilesToysAndThePlanRecordsTheFile) {
  ScratchDir dir;
  const fs::path data = dir / "smal_CVPR2017_data.pkl";
  fs::copy_file(data_path("smal_data_py2.pkl"), data);
  run_ok(smal_with(dir / "d", data));

  // Identity i's betas are row i of toys_betas (3 betas in the fixture), in every split.
  const body::AnimalIdentities toys = body::read_smal_data(data);
  const dataset::Manifest manifest = dataset::read_manifest(dir / "d/manifest.json");
  int checked = 0;
  for (const dataset::ShardRecord& record : manifest.shards) {
    const dataset::ShardReader shard(dir / "d" / record.file);
    const io::NdArray index = shard.read(dataset::Role::kIdentity, "index", 0, shard.num_samples());
    const io::NdArray betas = shard.read(dataset::Role::kIdentity, "betas", 0, shard.num_samples());
    ASSERT_EQ(betas.shape, (std::vector<std::int64_t>{shard.num_samples(), 3}));
    const auto* id = reinterpret_cast<const std::int32_t*>(index.data.data());
    const auto* b = reinterpret_cast<const float*>(betas.data.data());
    for (std::int64_t n = 0; n < shard.num_samples(); ++n, ++checked)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(b[3 * n + k], toys.toys_betas(id[2 * n], k)) << n;
  }
  EXPECT_EQ(checked, 404);
  const nlohmann::json plan = nlohmann::json::parse(manifest.plan_json);
  EXPECT_EQ(plan.at("smal_data").at("path"), data.string());
  EXPECT_EQ(plan.at("smal_data").at("sha256"), sha256_file(data));
  run_ok({"verify", (dir / "d").string(), "--model", "default-animal", "--sample", "4"});

  // A changed file: verify names it, and --resume finds another plan.
  testing::write_bytes(data, testing::read_text(data_path("smal_data_py2.pkl")) + " ");
  EXPECT_TRUE(fails_with(
      smplsynth({"verify", (dir / "d").string(), "--model", "default-animal", "--sample", "4"}), 1,
      {data.string(), "changed since the dataset was planned"}));
  std::vector<std::string> resume = smal_with(dir / "d", data);
  resume.push_back("--resume");
  EXPECT_NE(smplsynth(resume).status, 0);
}

// A pickled dict {"toys_betas": zeros (rows, cols) float64}, as SMAL's data file holds it.
std::string toys_pickle(int rows, int cols) {
  namespace pb = testing::pickle_bytes;
  const std::string zeros(static_cast<std::size_t>(8 * rows * cols), '\0');
  return pb::proto(2) + "}" + pb::short_binstring("toys_betas") +
         pb::ndarray_ops(pb::binint1(rows) + pb::binint1(cols) + pb::kTuple2, pb::dtype("f8"),
                         false, zeros) +
         "s.";
}

TEST(GenerateSmalData, RefusesAFileThatIsNotSmalsDataAndOtherPresets) {
  ScratchDir dir;
  // The default animal has 41 shape components; the preset needs 41 toys.
  testing::write_bytes(dir / "wide.pkl", toys_pickle(41, 42));
  EXPECT_TRUE(fails_with(smplsynth(smal_with(dir / "w", dir / "wide.pkl")), 1,
                         {"wide.pkl: toys_betas", "at most 41 betas", "got (41,42)"}));
  testing::write_bytes(dir / "few.pkl", toys_pickle(40, 3));
  EXPECT_TRUE(fails_with(smplsynth(smal_with(dir / "f", dir / "few.pkl")), 1,
                         {"few.pkl: toys_betas", "at least 41 toys", "got (40,3)"}));
  EXPECT_TRUE(fails_with(smplsynth(smal_with(dir / "a", data_path("tiny_model_py2.pkl"))), 2,
                         {"--smal-data", "tiny_model_py2.pkl: toys_betas", "missing",
                          "v_template"}));
  EXPECT_TRUE(fails_with(smplsynth(smal_with(dir / "b", dir / "none.pkl")), 2,
                         {"--smal-data", "none.pkl"}));
  EXPECT_TRUE(fails_with(smplsynth({"generate", "--preset", "npt", "--smal-data",
                                    data_path("smal_data_py2.pkl").string(), "--out",
                                    (dir / "c").string(), "--quiet"}),
                         2, {"--smal-data", "--preset smal"}));
  for (const char* out : {"w", "f", "a", "b", "c"}) EXPECT_FALSE(fs::exists(dir / out)) << out;
}

std::vector<std::string> small_animal(const fs::path& out, const std::string& layout) {
  return {"generate", "--model", "default-animal", "--ranges", "smal:3", "--identities", "2",
          "--triplets", "4", "--layout", layout, "--out", out.string(), "--quiet"};
}

TEST(PlyTree, WritesToyPlyFilesAsPymeshReadsThemWithTheH5LayoutsVertices) {
  ScratchDir dir;
  run_ok(small_animal(dir / "t", "ply-tree"));
  run_ok(small_animal(dir / "h", "h5"));
  // The names 3D-CoreNet's loader opens (data_path + 'toy_' + i + '_' + p + '.ply').
  for (int i = 0; i < 2; ++i)
    for (int p = 0; p < 3; ++p) {
      const std::string name = "toy_" + std::to_string(i) + "_" + std::to_string(p) + ".ply";
      EXPECT_TRUE(fs::is_regular_file(dir / "t" / name)) << name;
    }
  // The header rply (pymesh's reader) parses: x y z floats, a uchar-counted int list.
  const std::string bytes = testing::read_text(dir / "t/toy_1_2.ply");
  const std::string end = "end_header\n";
  const std::size_t body = bytes.find(end) + end.size();
  const std::string header = bytes.substr(0, body);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u) << header;
  EXPECT_NE(header.find("element vertex 3889\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 7774\n"
                        "property list uchar int vertex_indices\nend_header\n"),
            std::string::npos)
      << header;
  EXPECT_EQ(bytes.size(), body + 3889 * 12 + 7774 * 13);
  EXPECT_EQ(bytes[body + 3889 * 12], '\3');  // the first face's corner count

  // Each triplet's target in the h5 layout is the tree's file of its (identity, pose), exactly.
  const body::Model animal = body::load_default_animal();
  const dataset::ShardReader shard(dir / "h/train/shard-00000.h5");
  for (int n = 0; n < 4; ++n) {
    const std::vector<std::int32_t> index =
        io::to_c_order<std::int32_t>(shard.read(dataset::Role::kTarget, "index", n, 1), "index");
    const io::TriangleMesh mesh = io::read_mesh(
        dir / "t" / ("toy_" + std::to_string(index[0]) + "_" + std::to_string(index[1]) + ".ply"));
    const std::vector<float> stored = shard.vertices(dataset::Role::kTarget, n);
    ASSERT_EQ(mesh.vertices.rows(), 3889);
    for (int k = 0; k < 3889; ++k)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(mesh.vertices(k, c), stored[3 * k + c]) << n;
    EXPECT_EQ(mesh.faces, animal.arrays().faces);
  }
  // The train list, in the loaders' line form, names files that exist.
  const std::string list = testing::read_text(dir / "t/animal_train_list");
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), 4);
  EXPECT_EQ(list.rfind("toy_", 0), 0u);
  const std::vector<dataset::TripletDraw> listed = [&] {
    testing::write_bytes(dir / "list", list);
    return dataset::read_triplet_list(dir / "list");
  }();
  EXPECT_EQ(listed.size(), 4u);

  const Result verified = run_ok({"verify", (dir / "t").string(), "--model", "default-animal"});
  EXPECT_NE(verified.out.find("OK (6 files"), std::string::npos) << verified.out;
  // A damaged mesh is found by its regeneration; --resume keeps what is there.
  testing::write_bytes(dir / "t/toy_0_0.ply", bytes);
  EXPECT_EQ(smplsynth({"verify", (dir / "t").string(), "--model", "default-animal", "--sample",
                       "6"}).status,
            1);
}

TEST(PlyTree, TheAnimalProtocolsTestListIsThePublishedOneByteForByte) {
  dataset::PlanRequest request;
  request.preset = dataset::Preset::kSmal;
  request.layout = dataset::Layout::kPlyTree;
  const dataset::Plan plan = dataset::make_plan(request);
  EXPECT_EQ(dataset::tree_list_name(plan, "test"), "animal_test_list");  // test.py's name
  EXPECT_EQ(dataset::tree_list_name(plan, "train"), "animal_train_list");
  EXPECT_EQ(dataset::tree_list_text(plan, plan.split("test")),
            testing::read_text(dataset::protocol_lists_dir() / "3d-corenet-animal_test_list"));
  EXPECT_EQ(dataset::tree_mesh_name(plan, 40, 540), "toy_40_540.ply");
}

// The (columns, rows) the covered pixels of a render's EXR span.
std::pair<int, int> covered_extent(const fs::path& exr) {
  const io::ExrImage image = io::read_exr(exr);
  const std::vector<float>& object = image.find("object")->values;
  int left = image.width, right = -1, top = image.height, bottom = -1;
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c)
      if (object[static_cast<std::size_t>(r * image.width + c)] >= 0) {
        left = std::min(left, c), right = std::max(right, c);
        top = std::min(top, r), bottom = std::max(bottom, r);
      }
  return {right - left + 1, bottom - top + 1};
}

TEST(AnimalRender, TheZUpAnimalStandsInTheBodysViews) {
  ScratchDir dir;
  const body::Model animal = body::load_default_animal();
  io::write_mesh(dir / "rest.ply", {animal.arrays().v_template, animal.arrays().faces});
  run_ok({"render", "--model", "default-animal", (dir / "rest.ply").string(), "--camera",
          "front,side", "--size", "128x128", "--out", (dir / "out").string(), "--quiet"});
  // Face on it is narrow and tall (0.4 m across, 1.06 m from paws to ears); from its side long
  // (1.69 m nose to tail). Taken for y up, the front view would look down on its back instead.
  const auto [front_columns, front_rows] = covered_extent(dir / "out/rest-front.exr");
  EXPECT_GT(2 * front_rows, 3 * front_columns);
  const auto [side_columns, side_rows] = covered_extent(dir / "out/rest-side.exr");
  EXPECT_GT(side_columns, side_rows);
  EXPECT_GT(side_columns, 100);  // the length fills the image's width, inside the margins
}

}  // namespace
}  // namespace smplsynth::cli
