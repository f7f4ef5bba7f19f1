// The built-in default body (issue: default body). Uses the file the build made
// (build/<preset>/share/smplsynth/default_body.npz) and, once, a fresh synthesis.
#include "smplsynth/body/default_body.hpp"

#include <gtest/gtest.h>

#include <set>

#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/mesh_topology.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/self_intersection.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/io/file.hpp"
#include "support/model_checks.hpp"
#include "support/npt_table5.hpp"
#include "support/test_data.hpp"

namespace smplsynth::body {
namespace {

const Model& default_model() {
  static const Model model = load_default_model();
  return model;
}

RowMatrixXf shaped(const Model& model, const Eigen::VectorXf& betas) {
  return smplsynth::testing::shaped_rest(model, betas);
}

Eigen::VectorXf random_betas(std::uint64_t index) {
  RandomStream random(7, "default-body-test-betas", index);
  Eigen::VectorXf betas(10);
  for (int k = 0; k < 10; ++k)
    betas[k] = static_cast<float>(random.uniform(-4, 4));
  return betas;
}

std::vector<int> part_labels(const Model& model) {
  return smplsynth::testing::largest_weight_parts(model);
}

TEST(DefaultBody, HasSmplSizesAndLayout) {
  const Model& model = default_model();
  EXPECT_EQ(model.vertex_count(), 6890);
  EXPECT_EQ(model.face_count(), 13776);
  EXPECT_EQ(model.joint_count(), 24);
  EXPECT_EQ(model.shape_count(), 10);
  EXPECT_EQ(model.arrays().posedirs.cols(), 207);
  EXPECT_FALSE(model.has_pose_blend());  // zero correctives, documented in docs/default-body.md
  EXPECT_EQ(model.arrays().parents, std::vector<int>(smpl_parents().begin(), smpl_parents().end()));
}

TEST(DefaultBody, IsAClosedOutwardGenusZeroManifold) {
  const Model& model = default_model();
  const TopologyReport t = analyse_topology(model.arrays().v_template, model.arrays().faces);
  EXPECT_TRUE(t.is_closed_manifold()) << t.to_string();
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler_characteristic, 2);
  EXPECT_EQ(t.genus, 0);
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_GT(t.signed_volume, 0.04);  // outward; a 1.7 m adult is ~0.06 m³
  EXPECT_LT(t.signed_volume, 0.10);
  EXPECT_EQ(t.degenerate_faces, 0);
  EXPECT_EQ(t.unreferenced_vertices, 0);
}

TEST(DefaultBody, StandsInSmplsTPose) {
  const RowMatrixXf& v = default_model().arrays().v_template;
  const double height = v.col(1).maxCoeff() - v.col(1).minCoeff();
  EXPECT_GT(height, 1.65);
  EXPECT_LT(height, 1.75);
  // Arms horizontal along ±x: the span is about the height; left is +x; it faces +z (toes).
  EXPECT_NEAR(v.col(0).maxCoeff(), -v.col(0).minCoeff(), 5e-3);  // symmetric to a few mm
  EXPECT_GT(v.col(0).maxCoeff() - v.col(0).minCoeff(), 1.5);
  const auto skeleton = default_body_skeleton();
  EXPECT_GT(skeleton[20].x(), 0.5);                       // left wrist at +x
  EXPECT_GT(skeleton[10].z(), skeleton[7].z());           // toes in front of the ankle
  EXPECT_LT(skeleton[0].norm(), 0.05);                    // pelvis near the origin
  EXPECT_NEAR(skeleton[18].y(), skeleton[16].y(), 0.02);  // horizontal arm
}

TEST(DefaultBody, NoSelfIntersectionAtRestForManyShapes) {
  const Model& model = default_model();
  EXPECT_EQ(
      find_self_intersections(model.arrays().v_template, model.arrays().faces).intersecting_pairs,
      0);
  for (int i = 0; i < 20; ++i) {
    const SelfIntersectionReport r =
        find_self_intersections(shaped(model, random_betas(i)), model.arrays().faces);
    EXPECT_EQ(r.intersecting_pairs, 0) << "betas " << random_betas(i).transpose();
  }
}

TEST(DefaultBody, WeightsAreAPartitionOfUnityWithFourNonzeros) {
  const SparseRowMatrixXf& w = default_model().arrays().weights;
  EXPECT_TRUE(smplsynth::testing::is_partition_of_unity(w, 4));
}

TEST(DefaultBody, PartLabelsForm24ConnectedRegions) {
  const std::vector<int> regions = smplsynth::testing::part_region_counts(default_model());
  for (int j = 0; j < 24; ++j)
    EXPECT_EQ(regions[j], 1) << smpl_joint_names()[j];
}

TEST(DefaultBody, VerticesBelongToTheBoneTheySitOn) {
  const Model& model = default_model();
  const std::vector<int> label = part_labels(model);
  const RowMatrixXf& v = model.arrays().v_template;
  const auto skeleton = default_body_skeleton();
  // Mid-segment vertices (within 3 cm of the middle of a bone, measured along it) are owned by
  // the bone's joint; near a joint they blend two or more.
  for (const auto& [joint, child] :
       {std::pair{16, 18}, {18, 20}, {1, 4}, {4, 7}, {17, 19}, {2, 5}}) {
    const std::vector<int> middle =
        smplsynth::testing::mid_bone_vertices(v, skeleton[joint], skeleton[child], 0.12);
    for (const int i : middle)
      EXPECT_EQ(label[i], joint) << i;
    EXPECT_GT(middle.size(), 10u) << joint;
  }
  int blended = 0;
  for (int i = 0; i < model.vertex_count(); ++i)
    blended += Eigen::VectorXf(model.arrays().weights.row(i).transpose()).maxCoeff() < 0.9f;
  EXPECT_GT(blended, 1000);  // smooth transitions across every joint
}

TEST(DefaultBody, JointRegressorReproducesTheSkeletonFromNearbyVertices) {
  const auto skeleton = default_body_skeleton();
  EXPECT_TRUE(smplsynth::testing::regressor_reproduces(default_model(), skeleton, 1e-3, 0.25));
}

TEST(DefaultBody, JointsStayInsideTheBodyForAnyShape) {
  const Model& model = default_model();
  for (int i = 0; i < 20; ++i) {
    const RowMatrixXf body = shaped(model, random_betas(100 + i));
    const RowMatrixXf joints = RowMatrixXf(model.arrays().j_regressor * body);
    for (int j = 0; j < 24; ++j)
      EXPECT_TRUE(
          point_inside(body, model.arrays().faces, joints.row(j).transpose().cast<double>()))
          << smpl_joint_names()[j] << " betas " << random_betas(100 + i).transpose();
  }
}

TEST(DefaultBody, ShapeComponentsAreSmoothAndSizeable) {
  const Model& model = default_model();
  const RowMatrixXf& v = model.arrays().v_template;
  // Stature: +1 unit is a few centimetres taller; the field changes slowly across each edge.
  Eigen::VectorXf stature = Eigen::VectorXf::Zero(10);
  stature[0] = 1;
  const RowMatrixXf taller = shaped(model, stature);
  const double gain = (taller.col(1).maxCoeff() - taller.col(1).minCoeff()) -
                      (v.col(1).maxCoeff() - v.col(1).minCoeff());
  EXPECT_GT(gain, 0.03);
  EXPECT_LT(gain, 0.12);
  for (int k = 0; k < 10; ++k) {
    const RowMatrixXf d =
        Eigen::Map<const RowMatrixXf>(model.arrays().shapedirs.col(k).eval().data(), 6890, 3);
    EXPECT_GT(d.rowwise().norm().maxCoeff(), 0.004) << "component " << k << " does something";
    // The displacement's change across an edge relative to the edge's length.
    EXPECT_LT(smplsynth::testing::worst_edge_ratio(model.arrays().faces, v, d), 0.5)
        << "component " << k;
  }
}

TEST(DefaultBody, HundredTable5PosesStayFiniteWithoutStretchedEdges) {
  const Model& model = default_model();
  RandomStream random(3, "default-body-test-pose", 0);
  RowMatrixXf betas(100, 10), poses(100, 72);
  for (int i = 0; i < 100; ++i) {
    for (int k = 0; k < 10; ++k)
      betas(i, k) = static_cast<float>(random.normal());  // a population
    poses.row(i) = smplsynth::testing::table5_pose(random).transpose();
  }
  const BodyBatch out = forward_batch(model, betas, poses);
  ASSERT_TRUE(out.vertices.allFinite());
  for (int i = 0; i < 100; ++i) {
    const RowMatrixXf rest = shaped(model, betas.row(i).transpose());
    const RowMatrixXf posed = Eigen::Map<const RowMatrixXf>(out.vertices.row(i).data(), 6890, 3);
    EXPECT_LT(smplsynth::testing::worst_edge_ratio(model.arrays().faces, rest, posed), 3.0)
        << "pose " << i;
  }
}

TEST(DefaultBody, SynthesisIsDeterministicAndMatchesTheBuiltFile) {
  // A fresh synthesis in this process writes the same bytes as the build's `model synth` did.
  smplsynth::testing::ScratchDir dir;
  save_model_npz(synthesize_default_body(), dir / "fresh.npz", io::NpzCompression::kDeflate);
  EXPECT_EQ(io::read_file_bytes(dir / "fresh.npz"), io::read_file_bytes(default_model_path()));
}

}  // namespace
}  // namespace smplsynth::body
