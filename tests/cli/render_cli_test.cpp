// `smplsynth render`, run in-process: the default body from a mesh file and from a dataset
// triplet, the files it writes (read back with io::read_exr), `render --check`, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/io/exr_file.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::ScratchDir;

std::string rest_body_obj(const ScratchDir& dir) {
  const body::Model model = body::load_default_model();
  io::TriangleMesh mesh{model.arrays().v_template, model.arrays().faces};
  const std::string path = (dir / "rest.obj").string();
  io::write_mesh(path, mesh);
  return path;
}

TEST(RenderCli, WritesOneExrAndOnePngPerView) {
  ScratchDir dir;
  const std::string mesh = rest_body_obj(dir);
  const auto out = dir / "out";
  const Result result = smplsynth(
      {"render", "--camera", "front,side", mesh, "--size", "96x128", "--out", out.string()});
  ASSERT_EQ(result.status, 0) << result.err;
  for (const char* view : {"front", "side"}) {
    const auto exr = out / (std::string("rest-") + view + ".exr");
    EXPECT_TRUE(std::filesystem::exists(out / (std::string("rest-") + view + ".png"))) << view;
    const io::ExrImage image = io::read_exr(exr);
    EXPECT_EQ(image.width, 96);
    EXPECT_EQ(image.height, 128);
    for (const char* name :
         {"depth", "normal.X", "normal.Y", "normal.Z", "part", "vertex", "object"})
      ASSERT_NE(image.find(name), nullptr) << name;
    // The body has the model's topology, so its pixels carry parts in 0..23 (from the side a
    // few hide behind others), and the fitted camera keeps every depth at or beyond the
    // stand-off.
    const auto& part = image.find("part")->values;
    const auto& depth = image.find("depth")->values;
    const std::set<float> parts(part.begin(), part.end());
    EXPECT_GE(parts.size(), 1u + 16u) << view;  // background and at least 16 parts
    EXPECT_EQ(*parts.begin(), -1.0f);
    EXPECT_LE(*parts.rbegin(), 23.0f);
    if (std::string(view) == "front") {
      EXPECT_EQ(parts.size(), 1u + 24u);
    }
    int covered = 0;
    for (std::size_t i = 0; i < part.size(); ++i)
      if (part[i] >= 0) {
        ++covered;
        EXPECT_GE(depth[i], 1.0f - 1e-5f);
      }
    EXPECT_GT(covered, 500) << view;
  }
}

TEST(RenderCli, CheckPrintsChannelsAndStatistics) {
  ScratchDir dir;
  const std::string mesh = rest_body_obj(dir);
  ASSERT_EQ(smplsynth({"render", mesh, "--size", "32x64", "--projection", "pinhole", "--out",
                       dir.path().string(), "--quiet"})
                .status,
            0);
  const Result result = smplsynth({"render", "--check", (dir / "rest-front.exr").string()});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("32x64, 7 channels"), std::string::npos) << result.out;
  for (const char* name : {"depth", "normal.X", "part", "vertex", "object"})
    EXPECT_NE(result.out.find(std::string("\n") + name), std::string::npos) << name;
  EXPECT_NE(result.out.find("float32"), std::string::npos);
}

TEST(RenderCli, RendersADatasetTripletSideBySide) {
  ScratchDir dir;
  const auto data = dir / "data";
  ASSERT_EQ(smplsynth({"generate", "--out", data.string(), "--identities", "2", "--poses", "2",
                       "--triplets", "2", "--quiet", "--shuffle-vertices"})
                .status,
            0);
  const Result result = smplsynth({"render", "--from", data.string(), "--split", "train", "--index",
                                   "1", "--size", "192x96", "--out", (dir / "out").string()});
  ASSERT_EQ(result.status, 0) << result.err;
  const io::ExrImage image = io::read_exr(dir / "out" / "train-000001-front.exr");
  // Identity (0), pose (1) and target (2) from left to right.
  const auto& object = image.find("object")->values;
  std::vector<float> first_column_of(3, 1e9f);
  for (int row = 0; row < image.height; ++row)
    for (int column = 0; column < image.width; ++column) {
      const float id = object[std::size_t(row) * image.width + column];
      if (id >= 0)
        first_column_of[std::size_t(id)] =
            std::min(first_column_of[std::size_t(id)], float(column));
    }
  EXPECT_LT(first_column_of[0], first_column_of[1]);
  EXPECT_LT(first_column_of[1], first_column_of[2]);
  EXPECT_LT(first_column_of[2], float(image.width));
}

TEST(RenderCli, GenerateRenderWritesPassesNextToTheShards) {
  ScratchDir dir;
  const auto data = dir / "data";
  const Result result = smplsynth({"generate", "--out", data.string(), "--identities", "2",
                                   "--poses", "2", "--triplets", "2", "--quiet", "--render",
                                   "--render-camera", "front,top", "--render-size", "96x48"});
  ASSERT_EQ(result.status, 0) << result.err;
  // Two triplets, two views each, and nothing else.
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(data / "renders" / "train"))
    names.insert(entry.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"train-000000-front.exr", "train-000000-top.exr",
                                          "train-000001-front.exr", "train-000001-top.exr"}));
  const io::ExrImage image = io::read_exr(data / "renders" / "train" / "train-000001-top.exr");
  EXPECT_EQ(image.width, 96);
  const auto& object = image.find("object")->values;
  for (float id : {0.0f, 1.0f, 2.0f})
    EXPECT_NE(std::find(object.begin(), object.end(), id), object.end()) << id;
  // The dataset itself is untouched by the renders.
  EXPECT_EQ(smplsynth({"verify", data.string()}).status, 0);
}

TEST(RenderCli, RefusesBadInput) {
  ScratchDir dir;
  Result result = smplsynth({"render", "--check", (dir / "missing.exr").string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("missing.exr"), std::string::npos) << result.err;
  result = smplsynth({"render", "--out", dir.path().string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("expected exactly one of"), std::string::npos) << result.err;
  result =
      smplsynth({"render", rest_body_obj(dir), "--size", "12by3", "--out", dir.path().string()});
  EXPECT_EQ(result.status, 2);  // bad usage
  EXPECT_NE(result.err.find("--size"), std::string::npos) << result.err;
  result = smplsynth(
      {"render", "--camera", "front,under", rest_body_obj(dir), "--out", dir.path().string()});
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.err.find("--camera: unknown value 'under'; expected front, side, back, top or custom"),
            std::string::npos)
      << result.err;
}

// A mesh file with defects is read with one warning line per kind of defect, naming the file.
TEST(RenderCli, DefectiveMeshFilesAreNamedInWarnings) {
  ScratchDir dir;
  smplsynth::testing::write_bytes(dir / "bad.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0.5 -1 0.5\n"
                                  "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 2 5\n");
  const Result r = smplsynth({"render", (dir / "bad.obj").string(), "--out", dir.path().string(),
                              "--size", "32x32"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("smplsynth: warning: " + (dir / "bad.obj").string() +
                       ": 1 non-manifold edges"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace smplsynth::cli
