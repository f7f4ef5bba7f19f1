// smplsynth check — a transfer network checked end to end against a generated dataset's ground
// truth (smplsynth/transfer/check.hpp): PMD per split, baselines, vertex-order invariance and
// pose-noise robustness; a Markdown table like the seed's Table 4, JSON, and a contact sheet of
// the best and worst pairs (docs/transfer.md).
#include "smplsynth/transfer/check.hpp"

#include <chrono>
#include <span>
#include <memory>
#include <ostream>
#include <sstream>

#include "commands.hpp"
#include "named_option.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/progress.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/render/transfer_sheet.hpp"
#include "smplsynth/transfer/check_report.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::cli {
namespace {

struct CheckCliOptions {
  std::string weights;
  std::string variant = "original";
  std::string maxpool_weights;
  std::string data;
  std::vector<std::string> splits{"test-seen", "test-unseen"};
  std::vector<double> noise_cm{0.0, 0.5, 1.0, 2.0};
  std::string report;
  int sheet_pairs = 2;
  int batch = 8;
  int threads = 0;
  std::uint64_t seed = 0;
  bool quiet = false;
  bool json = false;
};

constexpr const char* kMarkdownName = "check.md";
constexpr const char* kJsonName = "check.json";
constexpr const char* kSheetName = "contact_sheet.png";

transfer::CheckedNetwork describe(const std::string& weights, const transfer::NptNetwork& network) {
  return {weights, sha256_file(weights), std::string(transfer::to_string(network.variant())),
          network.widths().to_string()};
}

// The best and the worst `pairs` triplets of every split, rerun for their meshes.
void write_sheet(const std::filesystem::path& path, transfer::NptNetwork& network,
                 const std::vector<dataset::DatasetSplit>& splits,
                 const std::vector<transfer::SplitCheck>& checks, int pairs) {
  std::vector<render::TransferSheetRow> rows;
  for (std::size_t s = 0; s < splits.size(); ++s) {
    const transfer::PmdSummary& summary = checks[s].network;
    std::vector<transfer::ScoredTriplet> chosen(
        summary.best.begin(),
        summary.best.begin() + std::min<std::ptrdiff_t>(pairs, summary.best.size()));
    chosen.insert(chosen.end(), summary.worst.begin(),
                  summary.worst.begin() + std::min<std::ptrdiff_t>(pairs, summary.worst.size()));
    for (const transfer::ScoredTriplet& t : chosen) {
      transfer::TripletMeshes m = transfer::transfer_triplet(network, splits[s], t.sample);
      rows.push_back(
          {std::move(m.identity), std::move(m.pose), std::move(m.prediction), std::move(m.target)});
    }
  }
  const std::vector<std::int32_t> faces = splits.front().reader.faces();
  const FaceMatrix face_matrix =
      Eigen::Map<const FaceMatrix>(faces.data(), static_cast<Eigen::Index>(faces.size() / 3), 3);
  render::write_transfer_sheet(path, rows, face_matrix);
}


void run_check(const CheckCliOptions& options, Output& output) {
  const auto start = std::chrono::steady_clock::now();
  set_thread_count(options.threads);
  // 1. Everything named is opened and checked before any work is done.
  std::vector<dataset::DatasetSplit> splits;
  for (const std::string& name : options.splits)
    splits.push_back(dataset::open_dataset_split(options.data, name));
  transfer::NptNetwork network(transfer::load_npt_weights(options.weights),
                               transfer::parse_npt_variant(options.variant, "--variant"));
  std::unique_ptr<transfer::NptNetwork> maxpool;
  if (!options.maxpool_weights.empty())
    maxpool = std::make_unique<transfer::NptNetwork>(
        transfer::load_npt_weights(options.maxpool_weights), transfer::NptVariant::kMaxPool);
  std::error_code error;
  if (!options.report.empty()) {
    std::filesystem::create_directories(options.report, error);
    if (error) fail(options.report, "cannot create the report folder (" + error.message() + ")");
  }

  // 2. The checks, split by split.
  transfer::CheckOptions check_options;
  check_options.batch = options.batch;
  check_options.seed = options.seed;
  check_options.noise_sigmas.clear();
  for (const double cm : options.noise_cm)
    check_options.noise_sigmas.push_back(cm / 100.0);
  std::int64_t total = 0;
  for (const dataset::DatasetSplit& split : splits)
    total += split.reader.num_samples();
  Progress progress(output.err, !options.quiet && !options.json && stderr_is_terminal(), "triplets",
                    total);
  check_options.progress = [&](std::int64_t count) { progress.advance(count); };
  transfer::CheckReport report;
  report.dataset = options.data;
  report.network = describe(options.weights, network);
  if (maxpool) report.baselines.push_back(describe(options.maxpool_weights, *maxpool));
  for (const dataset::DatasetSplit& split : splits)
    report.splits.push_back(transfer::check_split(network, maxpool.get(), split, check_options));
  progress.finish();

  // 3. The report: files in --report, the Markdown (or JSON) on stdout.
  if (!options.report.empty() && options.sheet_pairs > 0) {
    write_sheet(std::filesystem::path(options.report) / kSheetName, network, splits, report.splits,
                options.sheet_pairs);
    report.contact_sheet = kSheetName;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string markdown = transfer::check_markdown(report);
  const std::string json = transfer::check_json(report);
  if (!options.report.empty()) {
    io::write_file_atomically(std::filesystem::path(options.report) / kMarkdownName,
                              std::as_bytes(std::span(markdown)));
    io::write_file_atomically(std::filesystem::path(options.report) / kJsonName,
                              std::as_bytes(std::span(json)));
  }
  if (options.json)
    output.out << json;
  else if (!options.quiet)
    output.out << markdown;
  bool invariant = true;
  for (const transfer::SplitCheck& split : report.splits)
    invariant = invariant && split.order.passed;
  if (!invariant && !options.quiet)
    output.err << "smplsynth: warning: the network failed the vertex-order check (D.1)\n";
}

}  // namespace

void setup_check(CLI::App& app, Output& output) {
  auto options = std::make_shared<CheckCliOptions>();
  CLI::App* command = app.add_subcommand(
      "check",
      "Check a transfer network end to end on a generated dataset: PMD per split, baselines, "
      "vertex-order invariance and pose-noise robustness (docs/transfer.md)");
  command
      ->add_option("--weights", options->weights,
                   "NPT weights: a PyTorch checkpoint (torch.save(state_dict)) or smplsynth HDF5 "
                   "weights")
      ->required();
  command->add_option("--variant", options->variant, "network variant of --weights")
      ->capture_default_str()
      ->check(one_of(transfer::kNptVariantNames));
  command->add_option("--maxpool-weights", options->maxpool_weights,
                      "weights of the max-pool variant (seed C.2), run as a baseline on the same "
                      "triplets");
  command
      ->add_option("--data", options->data,
                   "a dataset folder made by `smplsynth generate` (layout h5)")
      ->required();
  command->add_option("--split", options->splits, "splits to check, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--report", options->report,
                      "folder that receives check.md, check.json and contact_sheet.png");
  command
      ->add_option("--noise-cm", options->noise_cm,
                   "D.2: standard deviations of the pose-mesh noise, in cm, comma-separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  command
      ->add_option("--sheet-pairs", options->sheet_pairs,
                   "best and worst pairs per split on the contact sheet (0: no sheet)")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  command->add_option("--batch", options->batch, "triplets per network call")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  command->add_option("--seed", options->seed, "seed of the check's shuffles and noise")
      ->capture_default_str();
  add_threads_option(*command, options->threads);
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->add_flag("--json", options->json, "print the report as JSON instead of Markdown");
  command->callback([options, &output] { run_check(*options, output); });
}

}  // namespace smplsynth::cli
