// `smplsynth export`, run in-process; the files are read back with OpenMesh itself: vertex count,
// unit normals that agree with the faces, part colours from the palette, the order ramp, the
// dataset triplet's names, and refusals.
#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <set>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/render/shade.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

OmMesh read_back(const std::filesystem::path& path, bool colours) {
  OmMesh mesh;
  mesh.request_vertex_normals();
  if (colours) mesh.request_vertex_colors();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal;
  if (colours) options += OpenMesh::IO::Options::VertexColor;
  EXPECT_TRUE(OpenMesh::IO::read_mesh(mesh, path.string(), options)) << path;
  EXPECT_TRUE(options.vertex_has_normal()) << path;
  if (colours) {
    EXPECT_TRUE(options.vertex_has_color()) << path;
  }
  return mesh;
}

// Every stored vertex normal is unit length and on the outer side of the vertex's faces.
void expect_outward_unit_normals(const OmMesh& mesh) {
  int inward = 0;
  for (const auto vh : mesh.vertices()) {
    const OmMesh::Normal n = mesh.normal(vh);
    ASSERT_NEAR(n.norm(), 1.0f, 1e-4f);
    OmMesh::Normal sum(0, 0, 0);
    for (const auto fh : mesh.vf_range(vh)) {
      auto it = mesh.cfv_begin(fh);
      const auto a = mesh.point(*it++), b = mesh.point(*it++), c = mesh.point(*it);
      sum += OpenMesh::cross(b - a, c - a);
    }
    inward += OpenMesh::dot(sum, n) <= 0;
  }
  EXPECT_EQ(inward, 0);
}

TEST(ExportCli, RangeDrawsWithPartColoursAsBinaryPly) {
  ScratchDir dir;
  const Result result = smplsynth({"export", "--ranges", "npt-code", "--count", "2", "--seed", "3",
                                   "--color", "parts", "--out", dir.path().string()});
  ASSERT_EQ(result.status, 0) << result.err;
  for (const char* name : {"sample-000000.ply", "sample-000001.ply"}) {
    EXPECT_NE(testing::read_text(dir / name).find("format binary_little_endian"),
              std::string::npos);
    const OmMesh mesh = read_back(dir / name, true);
    EXPECT_EQ(mesh.n_vertices(), 6890u);
    EXPECT_EQ(mesh.n_faces(), 13776u);
    expect_outward_unit_normals(mesh);
    std::set<std::array<int, 3>> palette, seen;
    for (const Eigen::Vector3f& c : render::part_palette())
      palette.insert({int(std::lround(c[0] * 255)), int(std::lround(c[1] * 255)),
                      int(std::lround(c[2] * 255))});
    for (const auto vh : mesh.vertices()) {
      const auto c = mesh.color(vh);
      seen.insert({c[0], c[1], c[2]});
    }
    EXPECT_EQ(seen, palette) << "all 24 part colours, and nothing else";
  }
}

TEST(ExportCli, DatasetTripletSideBySideWithOrderColours) {
  ScratchDir dir;
  const auto data = dir / "data";
  ASSERT_EQ(smplsynth({"generate", "--out", data.string(), "--identities", "2", "--poses", "2",
                       "--triplets", "2", "--quiet"})
                .status,
            0);
  const auto out = dir / "out";
  const Result result = smplsynth({"export", "--from", data.string(), "--split", "train", "--index",
                                   "1", "--color", "order", "--format", "off", "--weights",
                                   (data_path("transfer") / "small_original.zip.pt").string(),
                                   "--out", out.string()});
  ASSERT_EQ(result.status, 0) << result.err;
  for (const char* role : {"identity", "pose", "target", "prediction"}) {
    const OmMesh mesh = read_back(out / (std::string("train-000001-") + role + ".off"), true);
    ASSERT_EQ(mesh.n_vertices(), 6890u) << role;
    // The ramp runs from red (vertex 0) to magenta (the last vertex).
    const auto first = mesh.color(OmMesh::VertexHandle(0));
    const auto last = mesh.color(OmMesh::VertexHandle(6889));
    EXPECT_EQ((std::array<int, 3>{first[0], first[1], first[2]}), (std::array<int, 3>{255, 0, 0}));
    EXPECT_EQ((std::array<int, 3>{last[0], last[1], last[2]}), (std::array<int, 3>{255, 0, 255}));
  }
}

TEST(ExportCli, ObjWithNormalsByDefaultAndStl) {
  ScratchDir dir;
  ASSERT_EQ(smplsynth({"export", "--ranges", "npt-code", "--seed", "1", "--out",
                       dir.path().string(), "--quiet"})
                .status,
            0);
  const std::string obj = testing::read_text(dir / "sample-000000.obj");
  std::size_t normals = 0;
  for (std::size_t at = obj.find("\nvn "); at != std::string::npos; at = obj.find("\nvn ", at + 1))
    ++normals;
  EXPECT_EQ(normals, 6890u);
  expect_outward_unit_normals(read_back(dir / "sample-000000.obj", false));
  ASSERT_EQ(smplsynth({"export", "--ranges", "npt-code", "--seed", "1", "--format", "stl", "--out",
                       dir.path().string(), "--quiet"})
                .status,
            0);
  // Binary STL: an 80-byte header, a face count, 50 bytes per face.
  EXPECT_EQ(std::filesystem::file_size(dir / "sample-000000.stl"), 84u + 50u * 13776u);
}

// --index is quoted as given: CLI11's own conversion took a number past int64 as
// 9223372036854775807 and reported that.
TEST(ExportCli, AnIndexOutOfRangeIsQuotedAsGiven) {
  ScratchDir dir;
  for (const char* index : {"99999999999999999999", "-7", "1.5"}) {
    const Result result = smplsynth({"export", "--from", dir.path().string(), "--split", "train",
                                     "--index", index, "--out", (dir / "out").string()});
    EXPECT_EQ(result.status, 2) << index;
    EXPECT_NE(result.err.find("--index: must be an integer ≥ 0, got " + std::string(index)),
              std::string::npos)
        << result.err;
    EXPECT_EQ(result.err.find("9223372036854775807"), std::string::npos) << result.err;
  }
}

TEST(ExportCli, RefusesColoursWhereTheFormatHasNone) {
  ScratchDir dir;
  Result result = smplsynth({"export", "--ranges", "npt-code", "--color", "parts", "--format",
                             "obj", "--out", dir.path().string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("--color"), std::string::npos) << result.err;
  result = smplsynth(
      {"export", "--ranges", "npt-code", "--weights", "w.pt", "--out", dir.path().string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("needs --from"), std::string::npos) << result.err;
  result = smplsynth({"export", "--out", dir.path().string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("expected exactly one of"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace smplsynth::cli
