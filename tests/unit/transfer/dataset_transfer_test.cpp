// Tests for smplsynth/transfer/dataset_transfer.hpp on small datasets of the tiny model. The
// checks do not trust the network: a network whose last convolution is zero predicts the
// identity's bounding-box centre for every vertex, so its PMD is known from the targets alone;
// and the max-pool network is equivariant to the identity's vertex order and blind to the pose
// mesh's, so a shuffled dataset must give the same predictions in model order as an unshuffled one.
#include "smplsynth/transfer/dataset_transfer.hpp"

#include <gtest/gtest.h>

#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/generate.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "support/test_data.hpp"
#include "support/tiny_datasets.hpp"
#include "support/weights_files.hpp"

namespace smplsynth::transfer {
namespace {

using dataset::DatasetSplit;
using dataset::open_dataset_split;
using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

using smplsynth::testing::kSmallWidths;

dataset::Plan small_plan(bool shuffle) {
  return smplsynth::testing::tiny_plan({.seed = 11, .shuffle_vertices = shuffle});
}

using smplsynth::testing::generate_tiny;

// Rows of a dataset in a file, as doubles.
std::vector<double> read_all(const std::filesystem::path& file, std::string_view name) {
  return io::to_c_order<double>(io::hdf5::File::open(file).root().open_dataset(name).read(), name);
}

SplitTransferResult run_split(const NptWeights& weights, NptVariant variant,
                              const std::filesystem::path& dataset_dir,
                              const std::filesystem::path& out, int batch = 2) {
  NptNetwork network(weights, variant);
  const DatasetSplit split = open_dataset_split(dataset_dir, "train");
  SplitTransferRequest request;
  request.out = out;
  request.batch = batch;
  request.weights_name = "random";
  return transfer_split(network, split, request);
}

TEST(DatasetTransfer, AZeroNetworkPredictsTheIdentitysCentre) {
  ScratchDir dir;
  const dataset::Plan plan = small_plan(false);
  generate_tiny(plan, dir / "data");
  NptWeights weights = random_npt_weights(kSmallWidths, 3);
  weights.decoder[3].weight.setZero();  // conv4 → 0, so 2·tanh(0) = 0 before moving back
  weights.decoder[3].bias.setZero();
  const SplitTransferResult result =
      run_split(weights, NptVariant::kOriginal, dir / "data", dir / "train.h5");
  ASSERT_EQ(result.triplets, 5);

  const dataset::ShardReader data(dir / "data" / "dataset.h5", "train");
  const std::int64_t V = data.vertex_count();
  const std::vector<double> predicted = read_all(dir / "train.h5", "vertices");
  const std::vector<double> pmd_values = read_all(dir / "train.h5", "pmd");
  const std::vector<double> triplets = read_all(dir / "train.h5", "triplet");
  ASSERT_EQ(predicted.size(), static_cast<std::size_t>(5 * V * 3));
  double mean = 0.0;
  for (std::int64_t n = 0; n < 5; ++n) {
    const std::vector<float> identity = data.vertices(dataset::Role::kIdentity, n);
    const std::vector<float> target = data.vertices(dataset::Role::kTarget, n);
    // The identity's box centre, and the target's mean squared centred coordinate.
    double expected_pmd = 0.0;
    for (int k = 0; k < 3; ++k) {
      double lo = 1e9, hi = -1e9, tlo = 1e9, thi = -1e9;
      for (std::int64_t v = 0; v < V; ++v) {
        lo = std::min<double>(lo, identity[3 * v + k]),
        hi = std::max<double>(hi, identity[3 * v + k]);
        tlo = std::min<double>(tlo, target[3 * v + k]),
        thi = std::max<double>(thi, target[3 * v + k]);
      }
      for (std::int64_t v = 0; v < V; ++v) {
        ASSERT_NEAR(predicted[(n * V + v) * 3 + k], (lo + hi) / 2, 1e-6) << n << " " << v;
        const double centred = target[3 * v + k] - (tlo + thi) / 2;
        expected_pmd += centred * centred / (3.0 * static_cast<double>(V));
      }
    }
    EXPECT_NEAR(pmd_values[n], expected_pmd, 1e-9 * expected_pmd) << n;
    mean += expected_pmd / 5;
    // The triplet is the plan's draw (dataset/plan.hpp).
    const dataset::TripletDraw t = dataset::draw_triplet(plan, plan.split("train"), n);
    EXPECT_EQ(triplets[4 * n + 0], t.identity);
    EXPECT_EQ(triplets[4 * n + 1], t.identity_pose);
    EXPECT_EQ(triplets[4 * n + 2], t.pose_identity);
    EXPECT_EQ(triplets[4 * n + 3], t.pose);
  }
  EXPECT_NEAR(result.pmd_mean, mean, 1e-9 * mean);
  const io::hdf5::Group root = io::hdf5::File::open(dir / "train.h5").root();
  EXPECT_EQ(root.string_attribute("format"), "smplsynth-transfer-predictions");
  EXPECT_EQ(root.string_attribute("split"), "train");
  EXPECT_EQ(root.string_attribute("variant"), "original");
  EXPECT_DOUBLE_EQ(root.real_attribute("pmd_mean"), result.pmd_mean);
  EXPECT_EQ(read_all(dir / "train.h5", "faces"), read_all(dir / "data" / "dataset.h5", "faces"));
}

TEST(DatasetTransfer, ShuffledVerticesGiveTheSamePredictionsInModelOrder) {
  ScratchDir dir;
  generate_tiny(small_plan(false), dir / "plain");
  generate_tiny(small_plan(true), dir / "shuffled");
  const NptWeights weights = random_npt_weights(kSmallWidths, 5);
  const SplitTransferResult plain =
      run_split(weights, NptVariant::kMaxPool, dir / "plain", dir / "plain.h5", 3);
  const SplitTransferResult shuffled =
      run_split(weights, NptVariant::kMaxPool, dir / "shuffled", dir / "shuffled.h5", 2);
  const std::vector<double> a = read_all(dir / "plain.h5", "vertices");
  const std::vector<double> b = read_all(dir / "shuffled.h5", "vertices");
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  EXPECT_LT(worst, 1e-5);  // only the order of the instance norms' sums differs
  EXPECT_GT(plain.pmd_mean, 0.0);
  EXPECT_NEAR(plain.pmd_mean, shuffled.pmd_mean, 1e-4 * plain.pmd_mean);
}

TEST(DatasetTransfer, AFailureLeavesNoPredictionsFile) {
  ScratchDir dir;
  generate_tiny(small_plan(false), dir / "data");
  // The output folder does not exist: creating the file fails before anything is written.
  EXPECT_TRUE(throws_error_with(
      [&] {
        run_split(random_npt_weights(kSmallWidths, 1), NptVariant::kOriginal, dir / "data",
                  dir / "missing" / "train.h5");
      },
      {"train.h5.partial"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace
}  // namespace smplsynth::transfer
