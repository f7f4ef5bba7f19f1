// io::write_gltf's static meshes (no joints), read back by the independent reader of
// tests/support/gltf_reader.hpp; the skinned files are tested through the command
// (tests/cli/export_gltf_cli_test.cpp).
#include "smplsynth/io/gltf_file.hpp"

#include <gtest/gtest.h>

#include "smplsynth/core/error.hpp"
#include "support/gltf_reader.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

using smplsynth::testing::ScratchDir;

// A unit tetrahedron, with one colour a vertex.
GltfSkinnedMesh tetrahedron() {
  GltfSkinnedMesh mesh;
  mesh.name = "tetrahedron";
  mesh.positions = RowMatrixXf{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.normals = RowMatrixXf{{0, 0, -1}, {0, 0, -1}, {0, 0, -1}, {0, 0, 1}};  // not read back
  mesh.faces = FaceMatrix{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  mesh.colours = RowMatrixX<std::uint8_t>{{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}};
  return mesh;
}

TEST(GltfFile, AMeshWithoutJointsIsOneStaticNode) {
  ScratchDir dir;
  for (const char* name : {"static.glb", "static.gltf"}) {
    write_gltf(dir.path() / name, tetrahedron());
    const testing::GltfAsset asset = testing::read_gltf_asset(dir.path() / name);
    EXPECT_EQ(asset.json["nodes"].size(), 1u) << name;
    EXPECT_EQ(asset.json["nodes"][0]["mesh"], 0);
    EXPECT_EQ(asset.json["scenes"][0]["nodes"], nlohmann::json::array({0}));
    for (const char* absent : {"skins", "animations"})
      EXPECT_FALSE(asset.json.contains(absent)) << absent;
    const nlohmann::json& attributes = asset.json["meshes"][0]["primitives"][0]["attributes"];
    EXPECT_EQ(attributes.size(), 3u);  // POSITION, NORMAL, COLOR_0
    EXPECT_TRUE(testing::accessor_values(asset, attributes["POSITION"]).isApprox(tetrahedron().positions));
    const RowMatrixXf colours = testing::accessor_values(asset, attributes["COLOR_0"]);
    EXPECT_NEAR(colours(3, 0), 10 / 255.0f, 1e-6f);
    EXPECT_EQ(colours(3, 3), 1.0f);  // opaque
    const RowMatrixXf indices =
        testing::accessor_values(asset, asset.json["meshes"][0]["primitives"][0]["indices"]);
    EXPECT_EQ(indices.size(), 12);
    EXPECT_EQ(indices(2, 0), 1.0f);
  }
}

TEST(GltfFile, AStaticMeshMayLeaveOutItsNormals) {
  ScratchDir dir;
  GltfSkinnedMesh mesh = tetrahedron();
  mesh.normals.resize(0, 3);
  write_gltf(dir.path() / "bare.glb", mesh);
  const testing::GltfAsset asset = testing::read_gltf_asset(dir.path() / "bare.glb");
  const nlohmann::json& attributes = asset.json["meshes"][0]["primitives"][0]["attributes"];
  EXPECT_FALSE(attributes.contains("NORMAL"));
  EXPECT_TRUE(attributes.contains("POSITION"));
  mesh.normals.resize(2, 3);
  EXPECT_TRUE(testing::throws_error_with([&] { write_gltf(dir.path() / "bad.glb", mesh); },
                                         {"bad.glb", "normals: expected 4×3, got 2×3"}));
}

TEST(GltfFile, AStaticMeshRefusesSkinningArrays) {
  ScratchDir dir;
  GltfSkinnedMesh mesh = tetrahedron();
  mesh.weights = RowMatrixXf::Constant(4, 4, 0.25f);
  EXPECT_TRUE(testing::throws_error_with(
      [&] { write_gltf(dir.path() / "bad.glb", mesh); },
      {"bad.glb", "a mesh without joints is static", "expected no joint indices, weights"}));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad.glb"));
}

}  // namespace
}  // namespace smplsynth::io
