// Tests for smplsynth/body/checked_mesh.hpp: each defect counted on a hand-made OBJ, warnings
// worded with their counts, and NaN refused with its count.
#include "smplsynth/body/checked_mesh.hpp"

#include <gtest/gtest.h>


#include "support/test_data.hpp"

namespace smplsynth::body {
namespace {

using namespace smplsynth::testing;

// A tetrahedron (closed, 4 faces) plus: a fin — vertex 4 with a face on edge (0, 1), which makes
// that edge non-manifold (three faces) —, a collapsed face (1, 1, 2), a zero-area face of three
// collinear points 5, 6, 7, and an unreferenced vertex 8.
constexpr std::string_view kDefective =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0.5 -1 0.5\n"
    "v 2 0 0\nv 3 0 0\nv 4 0 0\nv 9 9 9\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    "f 1 2 5\n"
    "f 2 2 3\n"
    "f 6 7 8\n";

TEST(CheckedMesh, CountsEachDefect) {
  ScratchDir dir;
  write_bytes(dir / "bad.obj", kDefective);
  const CheckedMesh checked = read_checked_mesh(dir / "bad.obj");
  EXPECT_EQ(checked.mesh.vertices.rows(), 9);
  EXPECT_EQ(checked.defects.non_manifold_edges, 1);
  EXPECT_EQ(checked.mesh.faces.rows(), 7);  // the reader keeps every face, the collapsed one too
  EXPECT_EQ(checked.defects.degenerate_faces, 2);
  EXPECT_EQ(checked.defects.unreferenced_vertices, 1);
  const auto warnings = checked.defects.warnings();
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(warnings[0].find("1 non-manifold edges"), std::string::npos);
  EXPECT_NE(warnings[1].find("2 degenerate faces"), std::string::npos);
  EXPECT_NE(warnings[2].find("1 unreferenced vertices"), std::string::npos);

}

TEST(CheckedMesh, CleanMeshHasNoWarnings) {
  ScratchDir dir;
  write_bytes(dir / "tet.obj",
              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  EXPECT_TRUE(read_checked_mesh(dir / "tet.obj").defects.warnings().empty());
}

TEST(CheckedMesh, NanIsAnErrorWithItsCount) {
  ScratchDir dir;
  write_bytes(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 -inf\nf 1 2 3\n");
  EXPECT_TRUE(throws_error_with([&] { read_checked_mesh(dir / "nan.obj"); },
                                {"nan.obj:2", "'nan'", "2 non-finite numbers"}));
}

}  // namespace
}  // namespace smplsynth::body
