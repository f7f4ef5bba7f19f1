// smplsynth verify DIR — checks a generated dataset and remakes some of its samples bit for bit.
#include "smplsynth/dataset/verify.hpp"

#include <memory>
#include <ostream>

#include "commands.hpp"
#include "plan_flags.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/threading.hpp"

namespace smplsynth::cli {
namespace {

struct VerifyCliOptions {
  std::string dir;
  std::string model;
  std::int64_t sample = 8;
  std::uint64_t seed = 0;
  std::vector<std::string> splits;
  int threads = 0;
};

void run_verify(const VerifyCliOptions& options, Output& output) {
  set_thread_count(options.threads);
  const std::filesystem::path model = body::model_argument_path(options.model);
  const dataset::VerifyReport report =
      dataset::verify_dataset(options.dir, model, {options.sample, options.seed, options.splits});
  for (const std::string& problem : report.problems)
    output.out << with_flags(problem) << "\n";
  if (!report.ok())
    fail(options.dir, std::to_string(report.problems.size()) + " problem" +
                          (report.problems.size() == 1 ? "" : "s") + " found");
  output.out << options.dir << ": OK (" << report.files << " files, " << report.samples
             << " samples checked, " << report.regenerated << " regenerated bit for bit)\n";
}

}  // namespace

void setup_verify(CLI::App& app, Output& output) {
  auto options = std::make_shared<VerifyCliOptions>();
  CLI::App* command = app.add_subcommand(
      "verify",
      "Check a generated dataset: schema, counts, finite values, checksums, and a "
      "bit-for-bit regeneration of random samples");
  command->add_option("DIR", options->dir, "the dataset folder (with manifest.json)")->required();
  command->add_option("--model", options->model,
                      "the model it was made with (default: the built-in body)");
  command->add_option("--sample", options->sample, "samples to regenerate and compare")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  command->add_option("--seed", options->seed, "which samples to regenerate")
      ->capture_default_str();
  command->add_option("--split", options->splits, "check only this split (repeatable)");
  add_threads_option(*command, options->threads);
  command->callback([options, &output] { run_verify(*options, output); });
}

}  // namespace smplsynth::cli
