#include "smplsynth/body/mesh_topology.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "support/test_data.hpp"
#include "support/test_meshes.hpp"

namespace smplsynth::body {
namespace {

using namespace smplsynth::testing;  // throws_error_with; Mesh and its builders

// The unit cube [0,1]³ (plus `offset`): testing::cube, vertex v = x + 2y + 4z, 12 outward faces.
Mesh unit_cube(const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  return cube(1.0, offset + Eigen::Vector3d::Constant(0.5));
}

TopologyReport analyse(const Mesh& mesh) {
  return analyse_topology(mesh.vertices, mesh.faces);
}

TEST(AnalyseTopology, UnitCubeIsAClosedGenusZeroSurfaceOfVolumeOne) {
  const TopologyReport r = analyse(unit_cube());
  EXPECT_EQ(r.vertices, 8);
  EXPECT_EQ(r.faces, 12);
  EXPECT_EQ(r.edges, 18);  // 12 cube edges + 6 diagonals
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.non_manifold_vertices, 0);
  EXPECT_EQ(r.degenerate_faces, 0);
  EXPECT_EQ(r.unreferenced_vertices, 0);
  EXPECT_TRUE(r.is_closed_manifold());
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-12);
}

TEST(AnalyseTopology, VolumeDoesNotDependOnWhereTheMeshIs) {
  EXPECT_NEAR(analyse(unit_cube({3.5, -20.0, 7.25})).signed_volume, 1.0, 1e-9);
}

TEST(AnalyseTopology, InwardOrientationGivesNegativeVolume) {
  Mesh cube = unit_cube();
  cube.faces.col(1).swap(cube.faces.col(2));
  const TopologyReport r = analyse(cube);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_TRUE(r.is_closed_manifold());
  EXPECT_NEAR(r.signed_volume, -1.0, 1e-12);
}

TEST(AnalyseTopology, IcospheresHaveEulerCharacteristicTwo) {
  for (int level = 0; level <= 3; ++level) {
    const Mesh sphere = icosphere(level);
    const int V = 10 * (1 << (2 * level)) + 2;
    const int F = 20 * (1 << (2 * level));
    const int E = 3 * F / 2;  // every edge has two faces, every face three edges
    ASSERT_EQ(sphere.vertices.rows(), V);
    const TopologyReport r = analyse(sphere);
    EXPECT_EQ(r.faces, F);
    EXPECT_EQ(r.edges, E) << "level " << level;
    EXPECT_EQ(r.euler_characteristic, V - E + F);
    EXPECT_EQ(r.euler_characteristic, 2);
    EXPECT_EQ(r.genus, 0);
    EXPECT_TRUE(r.is_closed_manifold());
    EXPECT_TRUE(r.consistently_oriented);
    // An inscribed polyhedron: below the ball's volume, and close to it once refined.
    const double ball = 4.0 / 3.0 * std::numbers::pi;
    EXPECT_LT(r.signed_volume, ball);
    if (level == 3) {
      EXPECT_GT(r.signed_volume, 0.98 * ball);
    }
  }
}

TEST(AnalyseTopology, TorusHasGenusOne) {
  const TopologyReport r = analyse(torus(24, 16));
  EXPECT_EQ(r.vertices, 24 * 16);
  EXPECT_EQ(r.edges, 3 * 24 * 16);
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_EQ(r.genus, 1);
  EXPECT_TRUE(r.is_closed_manifold());
  EXPECT_TRUE(r.consistently_oriented);
  const double solid_torus = 2 * std::numbers::pi * std::numbers::pi * 1.0 * 0.3 * 0.3;
  EXPECT_NEAR(r.signed_volume, solid_torus, 0.05 * solid_torus);
}

TEST(AnalyseTopology, GenusAddsUpOverComponents) {
  const TopologyReport r = analyse(
      combine(combine(torus(12, 8), unit_cube({5, 0, 0})), combine(torus(10, 6), icosphere(1))));
  EXPECT_EQ(r.components, 4);
  EXPECT_EQ(r.euler_characteristic, 0 + 2 + 0 + 2);
  EXPECT_EQ(r.genus, 2);
  EXPECT_TRUE(r.is_closed_manifold());
}

TEST(AnalyseTopology, CountsBoundaryEdgesOfAnOpenMesh) {
  Mesh cube = unit_cube();
  cube.faces.conservativeResize(10, Eigen::NoChange);  // remove the two x = 1 triangles
  const TopologyReport r = analyse(cube);
  EXPECT_EQ(r.boundary_edges, 4);
  EXPECT_EQ(r.edges, 17);                // that square's diagonal is gone
  EXPECT_EQ(r.euler_characteristic, 1);  // a disc
  EXPECT_FALSE(r.is_closed_manifold());
  EXPECT_EQ(r.genus, -1);
  EXPECT_TRUE(r.consistently_oriented);

  const TopologyReport one = analyse(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}));
  EXPECT_EQ(one.boundary_edges, 3);
  EXPECT_EQ(one.edges, 3);
  EXPECT_EQ(one.euler_characteristic, 1);
  EXPECT_EQ(one.components, 1);
}

TEST(AnalyseTopology, DetectsAFlippedFace) {
  Mesh cube = unit_cube();
  std::swap(cube.faces(3, 1), cube.faces(3, 2));
  const TopologyReport r = analyse(cube);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_TRUE(r.is_closed_manifold());  // orientation is not connectivity
  EXPECT_EQ(r.genus, 0);
  // The flipped triangle (area ½, at z = 1) now counts its volume cone with the opposite sign.
  EXPECT_NEAR(r.signed_volume, 1.0 - 2 * (0.5 * 1.0 / 3.0), 1e-12);
}

TEST(AnalyseTopology, TwoTetrahedraSharingAVertexMakeABowtie) {
  // Tetrahedron a, b, c, d and a second one mirrored through d.
  const std::vector<Eigen::Vector3d> points = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1}, {0, 0, 0},
                                               {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  Mesh mesh = make_mesh(points, {{0, 1, 2},
                                 {0, 1, 3},
                                 {1, 2, 3},
                                 {0, 2, 3},  //
                                 {4, 5, 6},
                                 {4, 5, 3},
                                 {5, 6, 3},
                                 {4, 6, 3}});  //
  orient_away_from(mesh, Eigen::Vector3d(0.2, 0.2, 0.2), 0, 4);
  orient_away_from(mesh, Eigen::Vector3d(-0.2, -0.2, -0.2), 4, 8);
  const TopologyReport r = analyse(mesh);
  EXPECT_EQ(r.non_manifold_vertices, 1);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.euler_characteristic, 7 - 12 + 8);
  EXPECT_FALSE(r.is_closed_manifold());
  EXPECT_EQ(r.genus, -1);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.signed_volume, 2.0 / 6.0, 1e-12);
}

TEST(AnalyseTopology, ThreeFacesOnOneEdgeMakeANonManifoldEdge) {
  const Mesh book = make_mesh({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, -1, 0}},
                              {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const TopologyReport r = analyse(book);
  EXPECT_EQ(r.non_manifold_edges, 1);
  EXPECT_EQ(r.boundary_edges, 6);
  EXPECT_EQ(r.edges, 7);
  EXPECT_EQ(r.non_manifold_vertices, 0);  // each end has one (branched) fan
  EXPECT_FALSE(r.is_closed_manifold());
}

TEST(AnalyseTopology, CountsDegenerateFaces) {
  // Beside the cube, a triangle of three collinear points (zero area) and a thin but real one.
  Mesh cube = unit_cube();
  const Mesh slivers =
      make_mesh({{2, 0, 0}, {3, 0, 0}, {4, 0, 0}, {2, 1, 0}, {3, 1, 0}, {4, 1.01, 0}},
                {{0, 1, 2}, {3, 4, 5}});
  TopologyReport r = analyse(combine(cube, slivers));
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_EQ(r.components, 3);
  EXPECT_EQ(r.boundary_edges, 6);

  // A collapsed face (a repeated index) counts as degenerate and leaves the topology alone.
  cube.faces.conservativeResize(13, Eigen::NoChange);
  cube.faces.row(12) << 0, 0, 1;
  r = analyse(cube);
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_EQ(r.edges, 18);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 0);
  EXPECT_TRUE(r.is_closed_manifold());
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-12);
}

TEST(AnalyseTopology, CountsUnreferencedVertices) {
  const TopologyReport r = analyse(combine(unit_cube(), make_mesh({{9, 9, 9}, {8, 8, 8}}, {})));
  EXPECT_EQ(r.vertices, 10);
  EXPECT_EQ(r.unreferenced_vertices, 2);
  EXPECT_EQ(r.euler_characteristic, 2);  // isolated points are not part of the surface
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.genus, 0);
}

TEST(AnalyseTopology, EmptyMeshIsNotAClosedManifold) {
  const TopologyReport r = analyse_topology(RowMatrixXf(0, 3), FaceMatrix(0, 3));
  EXPECT_EQ(r.edges, 0);
  EXPECT_EQ(r.components, 0);
  EXPECT_FALSE(r.is_closed_manifold());
  EXPECT_EQ(r.genus, -1);
}

TEST(AnalyseTopology, ToStringNamesTheCounts) {
  const std::string text = analyse(unit_cube()).to_string();
  for (const char* fragment :
       {"V 8", "F 12", "E 18", "euler characteristic 2", "genus 0", "1 component;",
        "closed manifold", "consistently oriented", "volume 1 m^3"})
    EXPECT_NE(text.find(fragment), std::string::npos) << fragment << " in " << text;
}

TEST(AnalyseTopology, RejectsBadArrays) {
  Mesh cube = unit_cube();
  cube.faces(3, 2) = 8;
  EXPECT_TRUE(throws_error_with([&] { analyse(cube); },
                                {"analyse_topology", "faces", "row 3", "vertex 8", "[0, 8)"}));
  cube.faces(3, 2) = -1;
  EXPECT_TRUE(throws_error_with([&] { analyse(cube); }, {"faces", "row 3", "vertex -1"}));
  EXPECT_TRUE(
      throws_error_with([&] { analyse_topology(RowMatrixXf::Zero(8, 2), unit_cube().faces); },
                        {"vertices", "expected (V,3), got (8,2)"}));
  Mesh nan = unit_cube();
  nan.vertices(5, 1) = std::nanf("");
  EXPECT_TRUE(throws_error_with([&] { analyse(nan); }, {"vertices", "row 5", "NaN"}));
}

}  // namespace
}  // namespace smplsynth::body
