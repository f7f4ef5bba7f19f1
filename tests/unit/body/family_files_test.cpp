// The five layouts of the SMPL family as files: random models of each family's exact layout,
// written as the official .npz and .pkl, loaded and posed against a float64 LBS written here;
// smplx's arguments (full_pose.hpp) against the same LBS.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <ostream>

#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/full_pose.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/random_model.hpp"
#include "smplsynth/core/random.hpp"
#include "support/official_model_files.hpp"
#include "support/test_data.hpp"

namespace smplsynth::body {
namespace {

using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

// Each layout as published (docs/model-files.md; smplx's body_models.py), typed in here.
struct FamilyCase {
  const char* name;
  ModelFamily family;
  bool v1_0;
  int V, F, J, K, E;
  bool left_hand, right_hand;  // hand PCA present
};
const FamilyCase kFamilyCases[] = {
    {"smpl", ModelFamily::kSmpl, false, 6890, 13776, 24, 10, 0, false, false},
    {"smplh", ModelFamily::kSmplh, false, 6890, 13776, 52, 16, 0, true, true},
    {"smplx", ModelFamily::kSmplx, false, 10475, 20908, 55, 400, 100, true, true},
    {"smplx_v1_0", ModelFamily::kSmplx, true, 10475, 20908, 55, 20, 10, true, true},
    {"mano", ModelFamily::kMano, false, 778, 1538, 16, 10, 0, false, true},
    {"smal", ModelFamily::kSmal, false, 3889, 7774, 33, 41, 0, false, false}};

void PrintTo(const FamilyCase& c, std::ostream* out) {
  *out << c.name;
}

// One random model per layout for the whole test program (SMPL-X's is 110 MB of arrays).
const Model& family_random_model(const FamilyCase& c) {
  static std::map<std::string, Model> models;
  const auto found = models.find(c.name);
  if (found != models.end()) return found->second;
  return models
      .emplace(c.name, make_random_model({.seed = 33, .family = c.family, .smplx_v1_0 = c.v1_0}))
      .first->second;
}

// ---- the independent reference: LBS in float64, dense, from the arrays as written ----------

Eigen::Matrix3d family_test_rodrigues(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  if (theta == 0) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d k = w / theta;
  Eigen::Matrix3d cross;
  cross << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
  return Eigen::Matrix3d::Identity() + std::sin(theta) * cross +
         (1 - std::cos(theta)) * cross * cross;
}

// Vertices (V×3, metres) of one body: shape blend with `coefficients` (the first K' columns),
// joints by the regressor, pose blend with (R_j − I) of joints 1..J−1, the chain, then each vertex
// v = Σ_j w_vj (R_j (v_posed − J_j) + t_j) with the world rotation R_j and position t_j of joint j.
Eigen::MatrixXd family_test_lbs(const ModelArrays& a, const Eigen::VectorXd& coefficients,
                                const Eigen::VectorXd& pose, const Eigen::Vector3d& transl) {
  const Eigen::Index V = a.v_template.rows(), J = static_cast<Eigen::Index>(a.parents.size());
  const Eigen::Index n = coefficients.size();
  Eigen::MatrixXd shaped = a.v_template.cast<double>();
  for (Eigen::Index v = 0; v < V; ++v)
    for (int c = 0; c < 3; ++c)
      shaped(v, c) += a.shapedirs.row(3 * v + c).head(n).cast<double>().dot(coefficients);
  const Eigen::MatrixXd joints = Eigen::MatrixXd(a.j_regressor.cast<double>()) * shaped;
  std::vector<Eigen::Matrix3d> local(J), rotation(J);
  std::vector<Eigen::Vector3d> position(J);
  Eigen::VectorXd feature(9 * (J - 1));
  for (Eigen::Index j = 0; j < J; ++j) {
    local[j] = family_test_rodrigues(pose.segment<3>(3 * j));
    const int p = a.parents[j];
    rotation[j] = p < 0 ? local[j] : Eigen::Matrix3d(rotation[p] * local[j]);
    position[j] = p < 0
                      ? Eigen::Vector3d(joints.row(j))
                      : Eigen::Vector3d(position[p] +
                                        rotation[p] * (joints.row(j) - joints.row(p)).transpose());
    if (j > 0)
      for (int e = 0; e < 9; ++e)
        feature[9 * (j - 1) + e] = local[j](e / 3, e % 3) - (e / 3 == e % 3 ? 1 : 0);
  }
  Eigen::MatrixXd out(V, 3);
  for (Eigen::Index v = 0; v < V; ++v) {
    Eigen::Vector3d posed = shaped.row(v).transpose();
    if (a.posedirs.cols() != 0)
      for (int c = 0; c < 3; ++c)
        posed[c] += a.posedirs.row(3 * v + c).cast<double>().dot(feature);
    Eigen::Vector3d skinned = Eigen::Vector3d::Zero();
    for (SparseRowMatrixXf::InnerIterator it(a.weights, v); it; ++it)
      skinned +=
          double(it.value()) *
          (rotation[it.col()] * (posed - joints.row(it.col()).transpose()) + position[it.col()]);
    out.row(v) = (skinned + transl).transpose();
  }
  return out;
}

// B bodies' betas (B×K in ±1), poses (B×3J in ±0.3 rad) and translations, exact in float.
struct FamilyTestParams {
  RowMatrixXf betas, pose, transl;
};
FamilyTestParams family_test_params(int B, int K, int J, std::uint64_t seed) {
  RandomStream random(seed, "family-files-test", 0);
  FamilyTestParams p{RowMatrixXf(B, K), RowMatrixXf(B, 3 * J), RowMatrixXf(B, 3)};
  for (RowMatrixXf* m : {&p.betas, &p.pose, &p.transl})
    for (Eigen::Index i = 0; i < m->size(); ++i)
      m->data()[i] = float(random.uniform(-1, 1) * (m == &p.pose ? 0.3 : 1.0));
  return p;
}

// The largest distance between the vertices of `out` and the reference's for the same bodies.
double family_test_error(const ModelArrays& reference, const BodyBatch& out,
                         const RowMatrixXf& coefficients, const RowMatrixXf& pose,
                         const RowMatrixXf& transl) {
  double worst = 0;
  for (Eigen::Index b = 0; b < pose.rows(); ++b) {
    const Eigen::MatrixXd expected = family_test_lbs(
        reference, coefficients.row(b).transpose().cast<double>(),
        pose.row(b).transpose().cast<double>(), transl.row(b).transpose().cast<double>());
    const RowMatrixXf got =
        Eigen::Map<const RowMatrixXf>(out.vertices.row(b).data(), reference.v_template.rows(), 3);
    worst = std::max(worst, (got.cast<double>() - expected).cwiseAbs().maxCoeff());
  }
  return worst;
}

class FamilyFiles : public ::testing::TestWithParam<FamilyCase> {};

TEST_P(FamilyFiles, RandomModelHasTheLayout) {
  const FamilyCase& c = GetParam();
  const Model& model = family_random_model(c);
  EXPECT_EQ(model.family(), c.family);
  EXPECT_EQ(model.vertex_count(), c.V);
  EXPECT_EQ(model.face_count(), c.F);
  EXPECT_EQ(model.joint_count(), c.J);
  EXPECT_EQ(model.shape_count(), c.K);
  EXPECT_EQ(model.arrays().expression_count, c.E);
  EXPECT_EQ(model.arrays().posedirs.cols(), 9 * (c.J - 1));
  EXPECT_EQ(model.arrays().hands_components_left.size(), c.left_hand ? 45 * 45 : 0);
  EXPECT_EQ(model.arrays().hands_mean_right.size(), c.right_hand ? 45 : 0);
  if (c.right_hand) {  // an orthonormal basis, rows = components
    const RowMatrixXf& q = model.arrays().hands_components_right;
    EXPECT_LT((q * q.transpose() - RowMatrixXf::Identity(45, 45)).cwiseAbs().maxCoeff(), 1e-5);
  }
  const Model again = make_random_model({.seed = 33, .family = c.family, .smplx_v1_0 = c.v1_0});
  EXPECT_EQ(again.arrays().shapedirs, model.arrays().shapedirs);
  EXPECT_EQ(again.arrays().hands_components_right, model.arrays().hands_components_right);
}

TEST_P(FamilyFiles, NpzAndPklLoadAndPoseAsTheReference) {
  const FamilyCase& c = GetParam();
  const Model& model = family_random_model(c);
  const ModelArrays& a = model.arrays();
  const FamilyTestParams p = family_test_params(2, c.K, c.J, 1);
  ScratchDir dir;
  for (const char* file : {"model.npz", "model.pkl"}) {
    testing::write_official_model(model, dir / file);
    const Model loaded = load_model(dir / file);
    EXPECT_EQ(loaded.family(), c.family) << file;
    EXPECT_EQ(loaded.shape_count(), c.K) << file;
    EXPECT_EQ(loaded.arrays().expression_count, c.E) << file;
    EXPECT_EQ(loaded.arrays().joint_names, a.joint_names) << file;  // the family's, by its tree
    EXPECT_EQ(loaded.arrays().faces, a.faces) << file;
    EXPECT_EQ(loaded.arrays().hands_components_left, a.hands_components_left) << file;
    EXPECT_EQ(loaded.arrays().hands_components_right, a.hands_components_right) << file;
    EXPECT_EQ(loaded.arrays().hands_mean_left, a.hands_mean_left) << file;
    EXPECT_EQ(loaded.arrays().hands_mean_right, a.hands_mean_right) << file;
    const BodyBatch out = forward_batch(loaded, p.betas, p.pose, p.transl);
    EXPECT_LE(family_test_error(a, out, p.betas, p.pose, p.transl), 1e-5) << file;
  }
}

TEST_P(FamilyFiles, AnArrayOfTheWrongShapeIsRefusedNamingItsKey) {
  const FamilyCase& c = GetParam();
  io::NpzArrays arrays = model_file_arrays(family_random_model(c));
  io::NdArray& regressor = arrays.at("J_regressor");  // (J,V) float32, C order: drop a row
  regressor.shape[0] -= 1;
  regressor.data.resize(regressor.data.size() / c.J * (c.J - 1));
  ScratchDir dir;
  testing::write_official_arrays(arrays, dir / "bad.npz");
  const std::string expected = "bad.npz: J_regressor: expected (" + std::to_string(c.J) + "," +
                               std::to_string(c.V) + "), got (" + std::to_string(c.J - 1) + "," +
                               std::to_string(c.V) + ")";
  EXPECT_TRUE(throws_error_with([&] { load_model(dir / "bad.npz"); }, {expected}));
}

INSTANTIATE_TEST_SUITE_P(Layouts, FamilyFiles, ::testing::ValuesIn(kFamilyCases),
                         [](const auto& info) { return std::string(info.param.name); });

const FamilyCase& family_case(const std::string& name) {
  for (const FamilyCase& c : kFamilyCases)
    if (c.name == name) return c;
  throw std::out_of_range(name);
}

TEST(FamilyFilesHands, AHandArrayOfTheWrongShapeIsRefusedNamingTheKey) {
  ScratchDir dir;
  io::NpzArrays mano = model_file_arrays(family_random_model(family_case("mano")));
  mano.at("hands_components").shape = {45, 44};
  mano.at("hands_components").data.resize(45 * 44 * sizeof(float));
  testing::write_official_arrays(mano, dir / "MANO_RIGHT.pkl");
  EXPECT_TRUE(
      throws_error_with([&] { load_model(dir / "MANO_RIGHT.pkl"); },
                        {"MANO_RIGHT.pkl: hands_components: expected (45,45), got (45,44)"}));
  io::NpzArrays smplh = model_file_arrays(family_random_model(family_case("smplh")));
  smplh.at("hands_meanr").shape = {44};
  smplh.at("hands_meanr").data.resize(44 * sizeof(float));
  testing::write_official_arrays(smplh, dir / "SMPLH_MALE.pkl");
  EXPECT_TRUE(throws_error_with([&] { load_model(dir / "SMPLH_MALE.pkl"); },
                                {"SMPLH_MALE.pkl: hands_meanr: expected (45,), got (44,)"}));
}

// ---- smplx's arguments ----------------------------------------------------------------------

// A 45×45 hand basis and a mean written here (not the random model's): component i is joint
// i/3's axis i%3 scaled by 0.5 + i/90, turned by a fixed mix of neighbouring angles.
RowMatrixXf family_test_components(double mix) {
  RowMatrixXf c = RowMatrixXf::Zero(45, 45);
  for (int i = 0; i < 45; ++i) {
    c(i, i) = float(0.5 + i / 90.0);
    c(i, (i + 1) % 45) = float(mix);
    c(i, (i + 7) % 45) = float(-mix / 2);
  }
  return c;
}
Eigen::VectorXf family_test_mean(double phase) {
  Eigen::VectorXf m(45);
  for (int i = 0; i < 45; ++i)
    m[i] = float(0.15 * std::sin(phase + i));
  return m;
}

TEST(FamilyFilesSmplx, PcaHandsExpressionAndFacePartsMatchTheReference) {
  ModelArrays written = family_random_model(family_case("smplx")).arrays();
  written.hands_components_left = family_test_components(0.2);
  written.hands_components_right = family_test_components(-0.3);
  written.hands_mean_left = family_test_mean(0.0);
  written.hands_mean_right = family_test_mean(1.0);
  ScratchDir dir;
  testing::write_official_model(Model(written, "test"), dir / "SMPLX_NEUTRAL.npz");
  const Model model = load_model(dir / "SMPLX_NEUTRAL.npz");

  const int B = 2;
  const FamilyTestParams p = family_test_params(B, 16, 55, 7);
  const FamilyTestParams q = family_test_params(B, 10, 4, 8);  // expression; PCA coefficients
  const RowMatrixXf left = q.pose.leftCols(6), right = q.pose.middleCols(6, 6);
  const PoseArguments arguments{{"betas", p.betas},
                                {"expression", q.betas},
                                {"global_orient", p.pose.leftCols(3)},
                                {"body_pose", p.pose.middleCols(3, 63)},
                                {"jaw_pose", p.pose.middleCols(66, 3)},
                                {"reye_pose", p.pose.middleCols(72, 3)},
                                {"left_hand_pose", left},
                                {"right_hand_pose", right}};
  const FullPose full = full_pose(model, arguments);

  // smplx's full pose, assembled here: [global, body 21, jaw, leye, reye, left 15, right 15].
  RowMatrixXf pose = RowMatrixXf::Zero(B, 165), coefficients = RowMatrixXf::Zero(B, 400);
  pose.leftCols(69) = p.pose.leftCols(69);
  pose.middleCols(72, 3) = p.pose.middleCols(72, 3);
  for (int b = 0; b < B; ++b)
    for (int k = 0; k < 45; ++k) {
      double l = written.hands_mean_left[k], r = written.hands_mean_right[k];
      for (int i = 0; i < 6; ++i) {
        l += double(left(b, i)) * written.hands_components_left(i, k);
        r += double(right(b, i)) * written.hands_components_right(i, k);
      }
      pose(b, 75 + k) = float(l);
      pose(b, 120 + k) = float(r);
    }
  coefficients.leftCols(16) = p.betas;
  coefficients.middleCols(300, 10) = q.betas;
  EXPECT_LT((full.pose - pose).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(full.betas, coefficients);
  const BodyBatch out = forward_batch(model, full.betas, full.pose, p.transl);
  EXPECT_LE(family_test_error(written, out, coefficients, pose, p.transl), 1e-5);

  // Axis-angle hands with a flat mean: the columns as given.
  HandPoseOptions axis_angle{.use_pca = false, .flat_hand_mean = true};
  const FullPose flat =
      full_pose(model, {{"left_hand_pose", p.pose.middleCols(75, 45)}}, axis_angle);
  EXPECT_EQ(flat.pose.middleCols(75, 45), p.pose.middleCols(75, 45));
  EXPECT_TRUE(flat.pose.rightCols(45).isZero());
  EXPECT_EQ(flat.betas.cols(), 0);
}

TEST(FamilyFilesSmplx, V10ExpressionTakesColumnsTenToTwenty) {
  const Model& model = family_random_model(family_case("smplx_v1_0"));
  const RowMatrixXf betas = RowMatrixXf::Constant(1, 10, 0.5f),
                    expression = RowMatrixXf::Constant(1, 4, 2.f);
  const FullPose full = full_pose(model, {{"betas", betas}, {"expression", expression}});
  ASSERT_EQ(full.betas.cols(), 20);
  EXPECT_EQ(full.betas.leftCols(10), betas);
  EXPECT_EQ(full.betas.middleCols(10, 4), expression);
  EXPECT_TRUE(full.betas.rightCols(6).isZero());
}

TEST(FamilyFilesArguments, ErrorsNameTheArgumentAndTheExpectedShape) {
  const Model& smplx = family_random_model(family_case("smplx"));
  const Model& smpl = family_random_model(family_case("smpl"));
  const Model& mano = family_random_model(family_case("mano"));
  const RowMatrixXf hand = RowMatrixXf::Zero(2, 45);
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(smplx, {{"left_hand_pose", hand}});
      },
      {"left_hand_pose: expected (B,6) PCA coefficients (num_pca_comps = 6), got (2,45)"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(smpl, {{"body_pose", RowMatrixXf::Zero(1, 63)}}, {}, "p.npz");
      },
      {"p.npz: body_pose: expected (B,69) axis-angle radians (23 joints), got (1,63)"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(smpl, {{"jaw_pose", RowMatrixXf::Zero(1, 3)}});
      },
      {"jaw_pose: unknown SMPL argument 'jaw_pose'",
       "expected global_orient, body_pose or betas"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(smplx, {{"expression", RowMatrixXf::Zero(1, 101)}});
      },
      {"expression: expected (B,E') with E' at most 100", "got (1,101)"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(smplx, {{"betas", RowMatrixXf::Zero(1, 301)}});
      },
      {"betas: expected (B,K') with K' at most 300"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(smplx, {{"global_orient", RowMatrixXf::Zero(2, 3)},
                          {"jaw_pose", RowMatrixXf::Zero(3, 3)}});
      },
      {"jaw_pose: expected 2 rows (B, as global_orient), got (3,3)"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(mano, {{"hand_pose", hand}}, {.num_pca_comps = 0});
      },
      {"num_pca_comps: expected 1..45, got 0"}));
  // MANO's 45 components mean axis-angle (smplx's MANO turns use_pca off).
  const FullPose mano45 = full_pose(mano, {{"hand_pose", hand}}, {.num_pca_comps = 45});
  EXPECT_EQ(mano45.pose.rightCols(45).rowwise() - mano.arrays().hands_mean_right.transpose(), hand);
  // An AMASS SMPL+H file has no hand PCA: axis-angle hands only.
  ModelArrays amass = family_random_model(family_case("smplh")).arrays();
  amass.hands_components_left.resize(0, 0);
  amass.hands_mean_left.resize(0);
  const Model smplh(amass, "model.npz");
  EXPECT_TRUE(throws_error_with(
      [&] {
        full_pose(smplh, {{"left_hand_pose", RowMatrixXf::Zero(1, 6)}});
      },
      {"left_hand_pose: PCA coefficients (`use_pca`) need the model's hand components",
       "model.npz lacks"}));
  const FullPose relaxed = full_pose(smplh, {}, {.use_pca = false});
  EXPECT_EQ(relaxed.pose.rows(), 1);
  EXPECT_TRUE(relaxed.pose.middleCols(66, 45).isZero());  // no mean in the file: zeros
  EXPECT_EQ(relaxed.pose.rightCols(45), smplh.arrays().hands_mean_right.transpose());
}

}  // namespace
}  // namespace smplsynth::body
