// Tests for smplsynth/transfer/npt_network.hpp. The independent reference is PyTorch: the
// fixtures hold small random networks in both checkpoint formats and PyTorch's outputs for them
// (tools/fixtures/make_npt_fixtures.py, the architecture in tools/npt/npt_model.py). The rest checks
// properties that follow from the architecture itself.
#include "smplsynth/transfer/npt_network.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <numeric>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/io/torch_checkpoint.hpp"
#include "support/test_data.hpp"

namespace smplsynth::transfer {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::throws_error_with;

constexpr double kParity = 1e-5;  // metres, max abs (the target)

// A (B,V,3) array as B×3V.
RowMatrixXf batch(const io::NpzArrays& arrays, const std::string& key) {
  const io::NdArray& array = arrays.at(key);
  std::vector<float> values = io::to_c_order<float>(array, key);
  return Eigen::Map<RowMatrixXf>(values.data(), array.shape[0], array.shape[1] * 3);
}

NptWeights load(const std::filesystem::path& path) {
  return npt_weights_from_state_dict(io::read_torch_checkpoint(path), path.string());
}

struct ParityCase {
  std::string variant, format;
};

class Parity : public ::testing::TestWithParam<ParityCase> {};
INSTANTIATE_TEST_SUITE_P(
    Fixtures, Parity,
    ::testing::Values(ParityCase{"original", "legacy"}, ParityCase{"original", "zip"},
                      ParityCase{"maxpool", "legacy"}, ParityCase{"maxpool", "zip"}),
    [](const auto& info) { return info.param.variant + "_" + info.param.format; });

TEST_P(Parity, MatchesPyTorch) {
  const auto& [variant, format] = GetParam();
  const auto dir = data_path("transfer");
  const io::NpzArrays pairs = io::read_npz(dir / "small_pairs.npz");
  NptNetwork network(load(dir / ("small_" + variant + "." + format + ".pt")),
                     parse_npt_variant(variant, "variant"));
  RowMatrixXf out;
  network.run(batch(pairs, "identity"),
              batch(pairs, variant == "original" ? "pose" : "pose_maxpool"), out);
  const double error = (out - batch(pairs, "out_" + variant)).cwiseAbs().maxCoeff();
  const double error64 = (out - batch(pairs, "out_" + variant + "_f64")).cwiseAbs().maxCoeff();
  RecordProperty("max_abs_vs_pytorch", std::to_string(error));
  EXPECT_LT(error, kParity);
  EXPECT_LT(error64, kParity);
}

// The full-width network, when tools/fixtures/make_npt_fixtures.py --full DIR has been run and
// SMPLSYNTH_NPT_FULL_FIXTURES=DIR is set (not committed: ~50 MB).
TEST(ParityFullWidth, MatchesPyTorchWhenAvailable) {
  const char* dir = std::getenv("SMPLSYNTH_NPT_FULL_FIXTURES");
  if (dir == nullptr) GTEST_SKIP() << "SMPLSYNTH_NPT_FULL_FIXTURES is not set";
  const io::NpzArrays pairs = io::read_npz(std::filesystem::path(dir) / "full_pairs.npz");
  for (const std::string format : {"legacy", "zip"})
    for (const auto variant : {NptVariant::kOriginal, NptVariant::kMaxPool}) {
      const std::string name(to_string(variant));
      NptNetwork network(load(std::filesystem::path(dir) / ("full." + format + ".pt")), variant);
      RowMatrixXf out;
      network.run(batch(pairs, "identity"),
                  batch(pairs, variant == NptVariant::kOriginal ? "pose" : "pose_maxpool"), out);
      const double error = (out - batch(pairs, "out_" + name)).cwiseAbs().maxCoeff();
      std::printf("full width, %s, %s: max abs %.3g m\n", name.c_str(), format.c_str(), error);
      EXPECT_LT(error, kParity) << name << " " << format;
    }
}

// Random V×3 points in a body-sized box around `offset`.
RowMatrixXf points(int count, std::uint64_t seed, Eigen::RowVector3f offset = {0, 0, 0}) {
  RandomStream random(seed, "npt-points", 0);
  RowMatrixXf p(count, 3);
  const float half[3] = {0.3f, 0.85f, 0.15f};
  for (int v = 0; v < count; ++v)
    for (int k = 0; k < 3; ++k)
      p(v, k) = offset[k] + float(random.uniform(-half[k], half[k]));
  return p;
}

NptWeights small_weights(std::uint64_t seed = 11) {
  return random_npt_weights(NptWidths{{8, 16, 32}, {35, 17, 8}}, seed);
}

RowMatrixXf permute_rows(const RowMatrixXf& m, const std::vector<int>& order) {
  RowMatrixXf out(m.rows(), m.cols());
  for (std::size_t i = 0; i < order.size(); ++i)
    out.row(i) = m.row(order[i]);
  return out;
}

std::vector<int> shuffled(int count, std::uint64_t seed) {
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  RandomStream random(seed, "npt-order", 0);
  for (int i = count - 1; i > 0; --i)
    std::swap(order[i], order[random.next_u64() % (i + 1)]);
  return order;
}

TEST(NptNetwork, OriginalIsEquivariantToAVertexOrderSharedByBothMeshes) {
  // Every layer is per vertex or a statistic over all vertices, and pose features pair with
  // identity vertices by index: one permutation of both meshes permutes the output rows.
  NptNetwork network(small_weights(), NptVariant::kOriginal);
  const RowMatrixXf identity = points(200, 1, {0.2f, 1.0f, 0.0f}), pose = points(200, 2);
  const std::vector<int> order = shuffled(200, 3);
  const RowMatrixXf out = network.transfer(identity, pose);
  const RowMatrixXf permuted =
      network.transfer(permute_rows(identity, order), permute_rows(pose, order));
  EXPECT_LT((permuted - permute_rows(out, order)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(NptNetwork, MaxPoolIgnoresThePoseVertexOrderAndCount) {
  NptNetwork network(small_weights(), NptVariant::kMaxPool);
  const RowMatrixXf identity = points(150, 4), pose = points(90, 5, {1.0f, 0.0f, 0.0f});
  const RowMatrixXf out = network.transfer(identity, pose);
  ASSERT_EQ(out.rows(), 150);
  const std::vector<int> order = shuffled(90, 6);
  EXPECT_LT((network.transfer(identity, permute_rows(pose, order)) - out).cwiseAbs().maxCoeff(),
            1e-6);
  const std::vector<int> identity_order = shuffled(150, 7);
  EXPECT_LT((network.transfer(permute_rows(identity, identity_order), pose) -
             permute_rows(out, identity_order))
                .cwiseAbs()
                .maxCoeff(),
            1e-6);
}

TEST(NptNetwork, OutputFollowsTheIdentityAndNotThePosePlacement) {
  NptNetwork network(small_weights(), NptVariant::kOriginal);
  const RowMatrixXf identity = points(100, 8), pose = points(100, 9);
  const Eigen::RowVector3f shift(1.5f, -2.0f, 0.25f);
  const RowMatrixXf out = network.transfer(identity, pose);
  const RowMatrixXf moved_identity = network.transfer(identity.rowwise() + shift, pose);
  const RowMatrixXf moved_pose = network.transfer(identity, pose.rowwise() + shift);
  EXPECT_LT(((moved_identity.rowwise() - shift) - out).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((moved_pose - out).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(NptNetwork, OutputLiesWithinTwoOfTheIdentityCentre) {
  // 2·tanh bounds the centred output by 2 m per coordinate, even for weights that saturate it.
  NptWeights weights = small_weights();
  weights.decoder[3].weight *= 1e4f;
  NptNetwork network(weights, NptVariant::kOriginal);
  const RowMatrixXf identity = points(64, 10, {3.0f, 3.0f, 3.0f});
  const RowMatrixXf out = network.transfer(identity, points(64, 11));
  const Eigen::RowVector3f centre =
      (identity.colwise().minCoeff() + identity.colwise().maxCoeff()) / 2;
  const float reach = (out.rowwise() - centre).cwiseAbs().maxCoeff();
  EXPECT_LE(reach, 2.0f);
  EXPECT_GT(reach, 1.99f);  // saturated: the bound is reached
}

TEST(NptNetwork, BatchesThreadsAndRepeatedCallsGiveTheSameBits) {
  NptNetwork network(small_weights(), NptVariant::kOriginal);
  RowMatrixXf identity(3, 3 * 120), pose(3, 3 * 120);
  for (int b = 0; b < 3; ++b) {
    const RowMatrixXf id = points(120, 20 + b), po = points(120, 30 + b);
    identity.row(b) = Eigen::Map<const Eigen::RowVectorXf>(id.data(), id.size());
    pose.row(b) = Eigen::Map<const Eigen::RowVectorXf>(po.data(), po.size());
  }
  const int before = thread_count();
  set_thread_count(2);
  RowMatrixXf all;
  network.run(identity, pose, all);
  set_thread_count(1);
  for (int b = 0; b < 3; ++b) {
    RowMatrixXf one;
    network.run(identity.row(b), pose.row(b), one);
    EXPECT_EQ(one, all.row(b)) << "pair " << b;
  }
  set_thread_count(before);
}

TEST(NptNetwork, BadInputIsNamed) {
  NptNetwork original(small_weights(), NptVariant::kOriginal);
  EXPECT_TRUE(throws_error_with([&] { original.transfer(points(100, 1), points(80, 2)); },
                                {"same vertex count", "identity 100", "pose 80", "maxpool"}));
  RowMatrixXf bad = points(50, 3);
  bad(7, 1) = std::nanf("");
  EXPECT_TRUE(throws_error_with([&] { original.transfer(bad, points(50, 4)); },
                                {"identity", "vertex 7", "non-finite"}));
  EXPECT_TRUE(
      throws_error_with([&] { original.transfer(points(50, 5), RowMatrixXf(50, 2)); }, {"V×3"}));
}

TEST(NptNetwork, VariantNames) {
  EXPECT_EQ(parse_npt_variant("maxpool", "variant"), NptVariant::kMaxPool);
  EXPECT_EQ(parse_npt_variant("original", "variant"), NptVariant::kOriginal);
  EXPECT_TRUE(throws_error_with([] { parse_npt_variant("maxpol", "variant"); },
                                {"variant: unknown value 'maxpol'; expected original or maxpool",
                                 "did you mean 'maxpool'?"}));
  EXPECT_EQ(to_string(NptVariant::kMaxPool), "maxpool");
}

}  // namespace
}  // namespace smplsynth::transfer
