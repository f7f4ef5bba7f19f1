// Tests for smplsynth/io/mesh_file.hpp: OBJ/PLY/OFF read and written, arrays unchanged in order
// and count, and clear errors for files a transfer cannot use.
#include "smplsynth/io/mesh_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "smplsynth/core/error.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

namespace fs = std::filesystem;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;
using smplsynth::testing::write_bytes;

// A tetrahedron with coordinates that need all of float32's digits, plus a fin: a fourth face
// on edge (0,1), which makes that edge non-manifold (three faces) — OpenMesh's own mesh types
// would move that face onto copied vertices.
TriangleMesh tetrahedron_with_fin() {
  TriangleMesh mesh;
  mesh.vertices.resize(5, 3);
  mesh.vertices << 0.1234567f, -1.0e-4f, 2.5f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f,
      1.0f / 3.0f, -0.75f, 0.5f, 1.7e-3f;
  mesh.faces.resize(5, 3);
  mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 1, 4;
  return mesh;
}

TEST(MeshFile, FormatsFromExtensions) {
  EXPECT_EQ(mesh_format_of("a/b.OBJ"), MeshFormat::kObj);
  EXPECT_EQ(mesh_format_of("b.ply"), MeshFormat::kPly);
  EXPECT_EQ(mesh_format_of("b.off"), MeshFormat::kOff);
  EXPECT_EQ(mesh_format_of("b.stl"), std::nullopt);
  EXPECT_EQ(to_string(MeshFormat::kPly), "ply");
}

TEST(MeshFile, PlyRoundTripIsExact) {
  ScratchDir dir;
  const TriangleMesh mesh = tetrahedron_with_fin();
  write_mesh(dir / "m.ply", mesh);
  const TriangleMesh back = read_mesh(dir / "m.ply");
  EXPECT_EQ(back.vertices, mesh.vertices);
  EXPECT_EQ(back.faces, mesh.faces);
}

TEST(MeshFile, ObjRoundTripKeepsOrderAndNanometres) {
  ScratchDir dir;
  const TriangleMesh mesh = tetrahedron_with_fin();
  write_mesh(dir / "m.obj", mesh);
  const TriangleMesh back = read_mesh(dir / "m.obj");
  ASSERT_EQ(back.vertices.rows(), 5);
  EXPECT_LE((back.vertices - mesh.vertices).cwiseAbs().maxCoeff(), 1e-9f + 1e-7f);
  EXPECT_EQ(back.faces, mesh.faces);
  // Nothing but the mesh and no partial file is left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(MeshFile, ReadsOffAndSplitsPolygonsIntoFans) {
  ScratchDir dir;
  write_bytes(dir / "quad.off",
              "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 0 1 4\n");
  const TriangleMesh mesh = read_mesh(dir / "quad.off");
  EXPECT_EQ(mesh.vertices.rows(), 5);
  ASSERT_EQ(mesh.faces.rows(), 3);
  EXPECT_EQ(mesh.faces.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(mesh.faces.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(mesh.faces.row(2), Eigen::RowVector3i(0, 1, 4));
  EXPECT_FLOAT_EQ(mesh.vertices(4, 2), 1.0f);
}

TEST(MeshFile, NonFiniteCoordinatesAreNamed) {
  ScratchDir dir;
  write_bytes(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "nan.obj"); },
                                {"nan.obj:2", "non-finite number 'nan'"}));
  write_bytes(dir / "inf.off", "OFF\n3 1 0\n0 0 0\n1 -INF 0\n0 1 0\n3 0 1 2\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "inf.off"); }, {"inf.off:4", "'-INF'"}));
  // Binary PLY stores the NaN itself; the reader passes it on and the check after reading finds it.
  TriangleMesh mesh = tetrahedron_with_fin();
  mesh.vertices(3, 1) = std::numeric_limits<float>::quiet_NaN();
  write_mesh(dir / "nan.ply", mesh);
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "nan.ply"); },
                                {"nan.ply", "vertex 3 has a non-finite coordinate"}));
}

TEST(MeshFile, AFullDiskIsAnErrorAndLeavesNoFile) {
  // OpenMesh's file writer once reported success on a full disk and left a truncated file under
  // the final name (issue 20). Simulated with a file size limit, every format must fail.
  ScratchDir dir;
  const TriangleMesh mesh = tetrahedron_with_fin();
  for (const char* name : {"m.obj", "m.ply", "m.off", "m.stl"}) {
    {
      testing::FileSizeLimit limit(64);
      ASSERT_TRUE(limit.ok());
      EXPECT_TRUE(throws_error_with([&] { export_mesh(dir / name, mesh, {}); }, {name})) << name;
    }
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));  // no partial file beside them either
  write_mesh(dir / "m.obj", mesh);        // and without the limit the same call works
  EXPECT_EQ(read_mesh(dir / "m.obj").faces.rows(), 5);
}

TEST(MeshFile, MeshesWithoutFacesAreRefused) {
  ScratchDir dir;
  write_bytes(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "points.obj"); },
                                {"points.obj", "no faces (3 vertices)"}));
}

TEST(MeshFile, OtherBadInput) {
  ScratchDir dir;
  write_bytes(dir / "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "range.obj"); },
                                {"range.obj:4", "face 0 names vertex 7; expected 1 to 3"}));
  write_bytes(dir / "mesh.stl", "solid\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "mesh.stl"); },
                                {"mesh.stl", "expected .obj, .ply or .off"}));
  EXPECT_TRUE(
      throws_error_with([&] { read_mesh(dir / "none.obj"); }, {"none.obj", "no such file"}));
  write_bytes(dir / "junk.ply", "not a ply file\n");
  EXPECT_TRUE(
      throws_error_with([&] { read_mesh(dir / "junk.ply"); },
                        {"junk.ply", "not a PLY file: expected its first line to be 'ply'"}));
  // A header cut short before end_header (found by mesh_fuzz: OpenMesh's reader looped).
  write_bytes(dir / "cut.ply",
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n0\n0 1 0\n3 0 2 1\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "cut.ply"); },
                                {"cut.ply:5", "PLY header line '0': expected format ascii"}));
  write_bytes(dir / "unnamed.ply",
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float\nend_header\n0\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "unnamed.ply"); },
                                {"unnamed.ply:4", "'property float'"}));
  write_bytes(dir / "count.ply",
              "ply\nformat ascii 1.0\nelement vertex 3x\nproperty float x\nend_header\n");
  EXPECT_TRUE(
      throws_error_with([&] { read_mesh(dir / "count.ply"); }, {"count.ply:3", "COUNT (decimal)"}));
  write_bytes(dir / "orphan.ply",
              "ply\nformat binary_little_endian 1.0\nproperty uchar blue\nelement face 4\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "orphan.ply"); },
                                {"orphan.ply:3", "(after an element)"}));
  write_bytes(dir / "negative.off", "OFF\n4\n-4 4 6\n0 0 0\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "negative.off"); },
                                {"negative.off", "OFF counts line '4': expected VERTICES FACES"}));
  write_bytes(dir / "huge.off", "OFF\n4 99999999 0\n0 0 0\n");
  EXPECT_TRUE(
      throws_error_with([&] { read_mesh(dir / "huge.off"); },
                        {"huge.off:2", "counts ≥ 0 that the 6 bytes after this line can hold"}));
  write_bytes(dir / "endless.ply", "ply\nformat ascii 1.0\ncomment no end\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "endless.ply"); },
                                {"endless.ply", "PLY header has no 'end_header' line"}));
  EXPECT_TRUE(throws_error_with([&] { write_mesh(dir / "m.off", tetrahedron_with_fin()); },
                                {"m.off", "expected .obj or .ply"}));
  EXPECT_TRUE(throws_error_with(
      [&] { write_mesh(dir / "missing" / "m.obj", tetrahedron_with_fin()); }, {"m.obj"}));
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

}  // namespace
}  // namespace smplsynth::io
