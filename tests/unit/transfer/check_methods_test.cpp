// Tests for the table of checked methods (smplsynth/transfer/check.hpp, CheckedMethod): a row a
// caller appends to standard_methods() is run on every triplet and reported in the Markdown and
// the JSON, and nothing else in either changes. Independent check: the appended method answers
// with the ground truth (the split's stored target of the triplet whose meshes it is given), so
// NPT's PMD, the mean vertex error and the scale-normalised PMD are all exactly 0.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "smplsynth/body/model_file.hpp"
#include "smplsynth/transfer/check_report.hpp"
#include "support/test_data.hpp"
#include "support/tiny_datasets.hpp"
#include "support/weights_files.hpp"

namespace smplsynth::transfer {
namespace {

using dataset::DatasetSplit;
using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;

constexpr const char* kGroundTruthKey = "ground_truth";
constexpr const char* kGroundTruthLabel = "ground truth (test only)";

// Answers each (identity, pose) row of a block with the target of the stored triplet that has
// those meshes; `stored` holds every triplet of the split, as stored.
PredictMeshes ground_truth_of(const dataset::TripletBlock& stored) {
  return [&stored](const RowMatrixXf& identity, const RowMatrixXf& pose, RowMatrixXf& out) {
    out.resize(identity.rows(), identity.cols());
    for (Eigen::Index b = 0; b < identity.rows(); ++b) {
      Eigen::Index n = 0;
      while (n < stored.identity.rows() &&
             !(stored.identity.row(n) == identity.row(b) && stored.pose.row(n) == pose.row(b)))
        ++n;
      ASSERT_LT(n, stored.identity.rows()) << "block row " << b << " is no stored triplet";
      out.row(b) = stored.target.row(n);
    }
  };
}

// The report of one split checked with `methods`, as `smplsynth check` assembles it (a checked
// network described, the time fixed).
CheckReport report_with(std::vector<CheckedMethod> methods, const body::Model& model,
                        const DatasetSplit& split, const CheckOptions& options) {
  CheckReport report;
  report.dataset = "data";
  report.model = "tiny model";
  report.network = CheckedNetwork{"net.pt", "0123456789abcdef", NptVariant::kOriginal, "widths"};
  report.methods = std::move(methods);
  report.splits.push_back(check_split(model, report.methods, split, options));
  return report;
}

// `text` without its lines that hold `fragment`.
std::string without_lines_holding(const std::string& text, const std::string& fragment) {
  std::istringstream lines(text);
  std::string kept, line;
  while (std::getline(lines, line))
    if (line.find(fragment) == std::string::npos) kept += line + "\n";
  return kept;
}

TEST(CheckedMethods, AnAppendedRowIsReportedAndChangesNothingElse) {
  ScratchDir dir;
  smplsynth::testing::generate_tiny(smplsynth::testing::tiny_plan({.triplets = 7, .shard_size = 3}),
                                    dir / "data");
  const DatasetSplit split = dataset::open_dataset_split(dir / "data", "train");
  const dataset::TripletBlock stored = read_triplets(split, 0, split.reader.num_samples());
  const SkeletonTransfer skeleton(body::load_model(data_path("tiny_model.npz")));
  NptNetwork network(random_npt_weights(smplsynth::testing::kSmallWidths, 3),
                     NptVariant::kOriginal);
  const CheckMethods methods{skeleton, &network, nullptr, "net.pt"};
  CheckOptions options;
  options.batch = 3;        // 7 triplets: a short last block
  options.details.reset();  // a detailed identity's ground truth is no stored target

  const CheckReport standard =
      report_with(standard_methods(methods), skeleton.model(), split, options);
  std::vector<CheckedMethod> table = standard_methods(methods);
  table.push_back(
      {.key = kGroundTruthKey, .label = kGroundTruthLabel, .predict = ground_truth_of(stored)});
  const CheckReport extended = report_with(table, skeleton.model(), split, options);

  // The ground truth scores 0 under every convention, on every triplet.
  const MethodCheck& truth = extended.splits.front().method(kGroundTruthKey);
  EXPECT_EQ(truth.pmd.mean, 0.0);
  EXPECT_EQ(truth.pmd.max, 0.0);
  EXPECT_EQ(truth.mean_vertex_error, 0.0);
  EXPECT_EQ(truth.scaled_pmd, 0.0);
  EXPECT_EQ(truth.pmd.worst.size(), 5u);
  EXPECT_EQ(standard.splits.front().find(kGroundTruthKey), nullptr);

  // Markdown: a row in Table 4 and one among the conventions; otherwise the same page.
  const std::string markdown = check_markdown(extended);
  EXPECT_NE(markdown.find("| ground truth (test only) | 0.00 |\n"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("| ground truth (test only) | train | 0.00 | 0.0 | 0.00 |\n"),
            std::string::npos)
      << markdown;
  EXPECT_EQ(without_lines_holding(markdown, kGroundTruthLabel), check_markdown(standard));

  // JSON: its key after the baselines' (the checked network first); otherwise the same object.
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(check_json(extended));
  nlohmann::ordered_json& train = json["splits"]["train"];
  std::vector<std::string> keys;
  for (const auto& item : train.items())
    keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"triplets", "network", "identity_unchanged", "skeleton",
                                            kGroundTruthKey, "order", "noise", "error_map"}));
  EXPECT_EQ(train[kGroundTruthKey]["mean"], 0.0);
  EXPECT_EQ(train[kGroundTruthKey]["scaled_pmd"], 0.0);
  train.erase(kGroundTruthKey);
  EXPECT_EQ(json, nlohmann::ordered_json::parse(check_json(standard)));
}

}  // namespace
}  // namespace smplsynth::transfer
