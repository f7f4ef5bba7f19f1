#include "smplsynth/body/forward.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "smplsynth/body/family.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/random_model.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/npz.hpp"
#include "support/test_data.hpp"

namespace smplsynth::body {
namespace {

using smplsynth::testing::data_path;

Model tiny_model() {
  return load_model(data_path("tiny_model_py2.pkl"));
}

// Random parameters: betas in ±3, joint angles in ±0.8 rad, translations in ±1 m.
struct Params {
  RowMatrixXf betas, pose, transl;
};
Params random_params(const Model& model, int B, std::uint64_t seed, int betas = 10) {
  RandomStream random(seed, "forward-test", 0);
  Params p{RowMatrixXf(B, betas), RowMatrixXf(B, 3 * model.joint_count()), RowMatrixXf(B, 3)};
  for (Eigen::Index i = 0; i < p.betas.size(); ++i)
    p.betas.data()[i] = float(random.uniform(-3, 3));
  for (Eigen::Index i = 0; i < p.pose.size(); ++i)
    p.pose.data()[i] = float(random.uniform(-0.8, 0.8));
  for (Eigen::Index i = 0; i < p.transl.size(); ++i)
    p.transl.data()[i] = float(random.uniform(-1, 1));
  return p;
}

// docs/design.md §4 written out literally in double precision, one body, dense matrices: the
// independent reference for the optimised pass (which fixes sum order, uses sparse weights, the
// I + Σ w(A − I) form, tiles and vector shuffles).
Eigen::MatrixXd reference_vertices(const Model& model, const Eigen::VectorXd& betas,
                                   const Eigen::VectorXd& pose, const Eigen::Vector3d& transl) {
  const ModelArrays& a = model.arrays();
  const int V = model.vertex_count(), J = model.joint_count();
  const Eigen::MatrixXd shapedirs = a.shapedirs.cast<double>().leftCols(betas.size());
  Eigen::VectorXd shaped_flat =
      Eigen::Map<const Eigen::VectorXf>(a.v_template.data(), 3 * V).cast<double>() +
      shapedirs * betas;
  const Eigen::MatrixXd shaped =
      Eigen::Map<Eigen::Matrix<double, -1, 3, Eigen::RowMajor>>(shaped_flat.data(), V, 3);
  const Eigen::MatrixXd joints = Eigen::MatrixXd(a.j_regressor.cast<double>()) * shaped;
  std::vector<Eigen::Matrix3d> r(J);
  Eigen::VectorXd feature(9 * (J - 1));
  for (int j = 0; j < J; ++j) {
    const Eigen::Vector3d w = pose.segment<3>(3 * j);
    r[j] = w.norm() == 0 ? Eigen::Matrix3d::Identity()
                         : Eigen::AngleAxisd(w.norm(), w.normalized()).matrix();
    if (j > 0)
      for (int e = 0; e < 9; ++e)
        feature[9 * (j - 1) + e] = r[j](e / 3, e % 3) - (e / 3 == e % 3);
  }
  Eigen::VectorXd posed_flat = shaped_flat;
  if (a.posedirs.cols() != 0) posed_flat += a.posedirs.cast<double>() * feature;
  std::vector<Eigen::Matrix4d> g(J), skin(J);
  for (int j = 0; j < J; ++j) {
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.topLeftCorner<3, 3>() = r[j];
    const int parent = a.parents[j];
    local.topRightCorner<3, 1>() = parent < 0 ? Eigen::Vector3d(joints.row(j))
                                              : Eigen::Vector3d(joints.row(j) - joints.row(parent));
    g[j] = parent < 0 ? local : Eigen::Matrix4d(g[parent] * local);
    skin[j] = g[j];
    skin[j].topRightCorner<3, 1>() -= g[j].topLeftCorner<3, 3>() * joints.row(j).transpose();
  }
  const Eigen::MatrixXd weights = Eigen::MatrixXd(a.weights.cast<double>());
  Eigen::MatrixXd out(V, 3);
  for (int v = 0; v < V; ++v) {
    Eigen::Matrix4d t = Eigen::Matrix4d::Zero();
    for (int j = 0; j < J; ++j)
      t += weights(v, j) * skin[j];
    out.row(v) = (t * posed_flat.segment<3>(3 * v).homogeneous()).head<3>() + transl;
  }
  return out;
}

RowMatrixXf vertices_of(const BodyBatch& batch, int b, int V) {
  return Eigen::Map<const RowMatrixXf>(batch.vertices.row(b).data(), V, 3);
}

TEST(Forward, ZeroPoseAndBetasGiveTheTemplateExactly) {
  for (const Model& model : {tiny_model(), make_random_model({.vertices = 1000})}) {
    const int J = model.joint_count();
    const Body body = forward_body(model, Eigen::VectorXf::Zero(10), Eigen::VectorXf::Zero(3 * J));
    EXPECT_EQ(body.vertices, model.arrays().v_template) << model.source();
  }
}

TEST(Forward, BetasAloneGiveTheShapeBlend) {
  const Model model = tiny_model();
  const Params p = random_params(model, 1, 1);
  const Body body = forward_body(model, p.betas.row(0).transpose(), Eigen::VectorXf::Zero(72));
  const Eigen::VectorXd shaped =
      Eigen::Map<const Eigen::VectorXf>(model.arrays().v_template.data(), 3 * 42).cast<double>() +
      model.arrays().shapedirs.cast<double>() * p.betas.row(0).transpose().cast<double>();
  const Eigen::VectorXf got = Eigen::Map<const Eigen::VectorXf>(body.vertices.data(), 3 * 42);
  EXPECT_LT((got.cast<double>() - shaped).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Forward, MatchesTheIndependentNumpyReference) {
  // tests/data/tiny_forward_ref.npz: docs/design.md §4 implemented separately in numpy float64.
  const io::NpzArrays ref = io::read_npz(data_path("tiny_forward_ref.npz"));
  const auto matrix = [&](const char* key, Eigen::Index rows) {
    const std::vector<float> values = io::to_c_order<float>(ref.at(key), key);
    return RowMatrixXf(Eigen::Map<const RowMatrixXf>(values.data(), rows, values.size() / rows));
  };
  const RowMatrixXf betas = matrix("betas", 6), pose = matrix("pose", 6),
                    transl = matrix("transl", 6);
  const RowMatrixXf vertices = matrix("vertices", 6), joints = matrix("joints", 6);
  for (const char* file : {"tiny_model.npz", "tiny_model_py2.pkl", "tiny_model_py3.pkl"}) {
    const BodyBatch out = forward_batch(load_model(data_path(file)), betas, pose, transl);
    EXPECT_LT((out.vertices - vertices).cwiseAbs().maxCoeff(), 1e-5) << file;
    EXPECT_LT((out.joints - joints).cwiseAbs().maxCoeff(), 1e-5) << file;
  }
}

TEST(Forward, MatchesTheLiteralFormulaOnALargeRandomModel) {
  // 2003 vertices: the vector skinning blocks and the scalar tail; K = 10, dense posedirs.
  const Model model = make_random_model({.vertices = 2003, .seed = 5});
  const Params p = random_params(model, 5, 2);
  const BodyBatch out = forward_batch(model, p.betas, p.pose, p.transl);
  for (int b = 0; b < 5; ++b) {
    const Eigen::MatrixXd expected = reference_vertices(
        model, p.betas.row(b).transpose().cast<double>(), p.pose.row(b).transpose().cast<double>(),
        p.transl.row(b).transpose().cast<double>());
    EXPECT_LT((vertices_of(out, b, 2003).cast<double>() - expected).cwiseAbs().maxCoeff(), 2e-5)
        << b;
  }
}

TEST(Forward, VerticesBoundToOneJointMoveRigidly) {
  // Fixture vertices with weight 1 on one joint and no pose correctives (tests/data/README.md).
  const Model model = tiny_model();
  const std::vector<std::pair<int, std::vector<int>>> groups = {
      {15, {0, 1, 16}}, {18, {8, 9, 41}}, {4, {2, 36}}};
  const Params p = random_params(model, 4, 3);
  const BodyBatch out = forward_batch(model, p.betas, p.pose, p.transl);
  const ModelArrays& a = model.arrays();
  for (int b = 0; b < 4; ++b) {
    const RowMatrixXf posed = vertices_of(out, b, 42);
    const Eigen::VectorXf shaped_flat =
        Eigen::Map<const Eigen::VectorXf>(a.v_template.data(), 126) +
        a.shapedirs * p.betas.row(b).transpose();
    const RowMatrixXf shaped = Eigen::Map<const RowMatrixXf>(shaped_flat.data(), 42, 3);
    const RowMatrixXf rest = RowMatrixXf(a.j_regressor * shaped);
    for (const auto& [joint, members] : groups) {
      // v = R_j (v_shaped − J_j) + G_j's translation, with G_j from the transforms output.
      const Eigen::Map<const Eigen::Matrix<float, 4, 4, Eigen::RowMajor>> g(
          out.transforms.row(b).data() + 16 * joint);
      for (const int v : members) {
        const Eigen::Vector3f expected =
            g.topLeftCorner<3, 3>() * (shaped.row(v) - rest.row(joint)).transpose() +
            g.topRightCorner<3, 1>();
        EXPECT_LT((posed.row(v).transpose() - expected).cwiseAbs().maxCoeff(), 1e-5)
            << b << " " << v;
        for (const int u : members)
          EXPECT_NEAR((posed.row(v) - posed.row(u)).norm(), (shaped.row(v) - shaped.row(u)).norm(),
                      1e-5);
      }
    }
  }
}

TEST(Forward, RotatingTheRootRotatesEverything) {
  const Model model = tiny_model();
  Params p = random_params(model, 1, 4);
  p.pose.leftCols(3).setZero();
  const BodyBatch upright = forward_batch(model, p.betas, p.pose, RowMatrixXf::Zero(1, 3));
  const Eigen::Vector3d omega(0.4, -1.1, 0.7);
  p.pose.leftCols(3) = omega.cast<float>().transpose();
  const BodyBatch turned = forward_batch(model, p.betas, p.pose, RowMatrixXf::Zero(1, 3));
  const Eigen::Matrix3f r =
      Eigen::AngleAxisd(omega.norm(), omega.normalized()).matrix().cast<float>();
  const Eigen::Vector3f pelvis = upright.joints.row(0).head<3>().transpose();
  EXPECT_LT((turned.joints.row(0).head<3>().transpose() - pelvis).norm(), 1e-6);
  for (int v = 0; v < 42; ++v) {
    const Eigen::Vector3f before = upright.vertices.row(0).segment<3>(3 * v).transpose();
    const Eigen::Vector3f after = turned.vertices.row(0).segment<3>(3 * v).transpose();
    EXPECT_LT((after - (r * (before - pelvis) + pelvis)).norm(), 1e-5) << v;
  }
}

TEST(Forward, BitsDoNotDependOnBatchOrderOrThreads) {
  const Model model = make_random_model({.vertices = 1501, .seed = 9});
  const Params p = random_params(model, 13, 5);  // 13 = 3 blocks of 4 and a remainder
  set_thread_count(2);
  const BodyBatch all = forward_batch(model, p.betas, p.pose, p.transl);
  set_thread_count(1);
  const BodyBatch serial = forward_batch(model, p.betas, p.pose, p.transl);
  EXPECT_EQ(all.vertices, serial.vertices);
  EXPECT_EQ(all.joints, serial.joints);
  set_thread_count(0);
  const RowMatrixXf reversed_betas = p.betas.colwise().reverse(),
                    reversed_pose = p.pose.colwise().reverse(),
                    reversed_transl = p.transl.colwise().reverse();
  const BodyBatch reversed = forward_batch(model, reversed_betas, reversed_pose, reversed_transl);
  for (int b = 0; b < 13; ++b) {
    EXPECT_EQ(all.vertices.row(b), reversed.vertices.row(12 - b)) << b;
    const Body one = forward_body(model, p.betas.row(b).transpose(), p.pose.row(b).transpose(),
                                  p.transl.row(b).transpose());
    EXPECT_EQ(
        RowMatrixXf(Eigen::Map<const RowMatrixXf>(one.vertices.data(), 1, one.vertices.size())),
        RowMatrixXf(all.vertices.row(b)))
        << b;
  }
}

TEST(Forward, ReusingThePassGivesTheSameResult) {
  const Model model = tiny_model();
  ForwardPass pass(model);
  const Params big = random_params(model, 9, 6), small = random_params(model, 2, 7);
  BodyBatch first, second, again;
  pass.run(big.betas, big.pose, big.transl, first);
  pass.run(small.betas, small.pose, small.transl, second);
  pass.run(big.betas, big.pose, big.transl, again);
  EXPECT_EQ(first.vertices, again.vertices);
  EXPECT_EQ(second.vertices.rows(), 2);
}

TEST(Forward, SkippingZeroPosedirsChangesNothing) {
  ModelArrays a = make_random_model({.vertices = 300, .seed = 1}).arrays();
  a.posedirs.setZero();
  const Model zero(a, "zero posedirs");
  a.posedirs.resize(a.posedirs.rows(), 0);
  const Model absent(a, "no posedirs");
  ASSERT_FALSE(zero.has_pose_blend());
  const Params p = random_params(zero, 3, 8);
  EXPECT_EQ(forward_batch(zero, p.betas, p.pose, p.transl).vertices,
            forward_batch(absent, p.betas, p.pose, p.transl).vertices);
  const Eigen::MatrixXd expected = reference_vertices(
      zero, p.betas.row(0).transpose().cast<double>(), p.pose.row(0).transpose().cast<double>(),
      p.transl.row(0).transpose().cast<double>());
  EXPECT_LT((vertices_of(forward_batch(zero, p.betas, p.pose, p.transl), 0, 300).cast<double>() -
             expected)
                .cwiseAbs()
                .maxCoeff(),
            2e-5);
}

TEST(Forward, FewerBetasThanComponentsPadWithZeros) {
  const Model model = tiny_model();
  Params p = random_params(model, 2, 9, 4);
  RowMatrixXf padded = RowMatrixXf::Zero(2, 10);
  padded.leftCols(4) = p.betas;
  EXPECT_EQ(forward_batch(model, p.betas, p.pose, p.transl).vertices,
            forward_batch(model, padded, p.pose, p.transl).vertices);
}

TEST(Forward, HundredRandomPosesStayFinite) {
  const Model model = tiny_model();
  const Params p = random_params(model, 100, 10);
  const BodyBatch out = forward_batch(model, p.betas, p.pose, p.transl);
  EXPECT_TRUE(out.vertices.allFinite());
  EXPECT_TRUE(out.transforms.allFinite());
}

TEST(Forward, BadShapesAreErrors) {
  const Model model = tiny_model();
  const Params p = random_params(model, 2, 11);
  using smplsynth::testing::throws_error_with;
  EXPECT_TRUE(
      throws_error_with([&] { forward_batch(model, p.betas, p.pose.leftCols(70), p.transl); },
                        {"pose: expected 72 columns"}));
  EXPECT_TRUE(
      throws_error_with([&] { forward_batch(model, RowMatrixXf::Zero(2, 11), p.pose, p.transl); },
                        {"betas", "at most 10"}));
  EXPECT_TRUE(
      throws_error_with([&] { forward_batch(model, p.betas, p.pose, RowMatrixXf::Zero(3, 3)); },
                        {"transl: expected (2,3)"}));
}

// Trees of 33 and 52 joints take the skinning kernel's two-table path (J ≤ 64): the literal
// formula, and the same bits for any threads and for a body alone.
TEST(Forward, TreesOfMoreThan32JointsMatchTheFormulaAndKeepTheirBits) {
  for (const ModelFamily family : {ModelFamily::kSmal, ModelFamily::kSmplh}) {
    const Model model = make_random_model({.seed = 3, .family = family});
    const int V = model.vertex_count();
    const Params p = random_params(model, 5, 11, model.shape_count());
    set_thread_count(2);
    const BodyBatch all = forward_batch(model, p.betas, p.pose, p.transl);
    set_thread_count(1);
    const BodyBatch serial = forward_batch(model, p.betas, p.pose, p.transl);
    set_thread_count(0);
    EXPECT_EQ(all.vertices, serial.vertices) << to_string(family);
    for (int b = 0; b < 5; ++b) {
      const Eigen::MatrixXd expected = reference_vertices(
          model, p.betas.row(b).transpose().cast<double>(),
          p.pose.row(b).transpose().cast<double>(), p.transl.row(b).transpose().cast<double>());
      EXPECT_LT((vertices_of(all, b, V).cast<double>() - expected).cwiseAbs().maxCoeff(), 2e-5)
          << to_string(family) << " " << b;
      const Body one = forward_body(model, p.betas.row(b).transpose(), p.pose.row(b).transpose(),
                                    p.transl.row(b).transpose());
      EXPECT_EQ(
          RowMatrixXf(Eigen::Map<const RowMatrixXf>(one.vertices.data(), 1, one.vertices.size())),
          RowMatrixXf(all.vertices.row(b)))
          << to_string(family) << " " << b;
    }
  }
}

}  // namespace
}  // namespace smplsynth::body
