// smplsynth ranges sample --ranges R --count N --seed S --out P.npz [--stream K] — draw betas and
// poses from a pose-range table, in the `forward --params` format.
#include <memory>
#include <ostream>
#include <vector>

#include "commands.hpp"
#include "ranges_for_model.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/ranges/sampler.hpp"

namespace smplsynth::cli {
namespace {

struct RangesSampleOptions {
  std::string ranges;
  std::string model;  // empty: the default body
  std::int64_t count = 0;
  std::uint64_t seed = 0;
  std::uint64_t stream = 0;
  std::string out;
  int threads = 0;
  bool quiet = false;
};

void run_ranges_sample(const RangesSampleOptions& options, Output& output) {
  if (options.count < 1)
    fail("--count", "expected at least 1, got " + std::to_string(options.count));
  set_thread_count(options.threads);
  refuse_output_over_input("--out", options.out, {options.ranges, options.model});
  const ranges::Sampler sampler(
      table_for_model(options.ranges, body::load_model_argument(options.model), output));
  const ranges::SampledBodies bodies =
      ranges::sample_bodies(sampler, options.seed, options.stream, options.count);
  const std::int64_t N = options.count, K = bodies.betas.cols();
  io::NpzArrays result;
  result["betas"] = io::make_ndarray<float>(
      std::span<const float>(bodies.betas.data(), std::size_t(bodies.betas.size())), {N, K});
  result["pose"] = io::make_ndarray<float>(
      std::span<const float>(bodies.pose.data(), std::size_t(bodies.pose.size())), {N, bodies.pose.cols()});
  io::write_npz(options.out, result);
  if (!options.quiet)
    output.out << "sampled " << N << " poses and shapes from '" << sampler.table().name
               << "' (seed " << options.seed << ", stream " << options.stream << "); wrote "
               << options.out << "\n";
}

}  // namespace

void setup_ranges_sample(CLI::App& ranges, Output& output) {
  auto options = std::make_shared<RangesSampleOptions>();
  CLI::App* command = ranges.add_subcommand(
      "sample", "Draw betas (B,K) and pose (B,3J) from a pose-range table into an npz");
  command->add_option("--ranges", options->ranges, "pose-range table: a TOML file or a shipped table's name (npt-code, ...)")->required();
  command->add_option("--model", options->model,
                      "model whose joints to pose (default: the built-in body, SMPL's 24)");
  command->add_option("--count", options->count, "B: how many (betas, pose) pairs")->required();
  command->add_option("--seed", options->seed, "seed of the counter-based streams")->required();
  command->add_option("--stream", options->stream, "independent stream of the same seed")
      ->capture_default_str();
  command
      ->add_option("--out", options->out,
                   "output npz: betas (B,K) float32, pose (B,3J) float32 axis-angle radians")
      ->required();
  add_threads_option(*command, options->threads);
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_ranges_sample(*options, output); });
}

}  // namespace smplsynth::cli
