// smplsynth bench transfer — NPT inference speed: seconds per pair, pairs/s per batch size, peak
// memory. tools/bench/transfer_vs_torch.sh runs it beside PyTorch.
#include <sys/resource.h>

#include <chrono>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "commands.hpp"
#include "named_option.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/transfer/npt_network.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::cli {
namespace {

struct BenchTransferOptions {
  std::string weights;
  std::string variant = "original";
  int vertices = 6890;
  int pose_vertices = 0;  // 0: as many as the identity
  std::vector<int> batches{1, 4, 8};
  int threads = 0;
  double seconds = 3.0;
};

// B point sets of V vertices in a body-sized box (0.6 × 1.7 × 0.3 m), as B×3V.
RowMatrixXf random_meshes(int B, int V, std::uint64_t seed) {
  RowMatrixXf m(B, 3 * V);
  const float half[3] = {0.3f, 0.85f, 0.15f};
  for (int b = 0; b < B; ++b) {
    RandomStream random(seed, "bench-transfer", static_cast<std::uint64_t>(b));
    for (int i = 0; i < 3 * V; ++i)
      m(b, i) = static_cast<float>(random.uniform(-half[i % 3], half[i % 3]));
  }
  return m;
}

// The process's peak resident set so far, in MB (getrusage: ru_maxrss is in KiB on Linux). It
// counts everything the process has touched: the packed weights, the scratch buffers, the inputs.
double peak_rss_mb() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void run_bench_transfer(const BenchTransferOptions& options, Output& output) {
  set_thread_count(options.threads);
  const transfer::NptVariant variant = transfer::parse_npt_variant(options.variant, "--variant");
  const bool random_weights = options.weights.empty();
  const transfer::NptWeights weights = random_weights
                                           ? transfer::random_npt_weights(transfer::NptWidths{}, 1)
                                           : transfer::load_npt_weights(options.weights);
  transfer::NptNetwork network(weights, variant);
  const int V = options.vertices;
  const int Vp = options.pose_vertices > 0 ? options.pose_vertices : V;
  if (variant == transfer::NptVariant::kOriginal && Vp != V)
    fail("bench transfer", "--pose-vertices must equal --vertices for the original variant");

  std::ostream& o = output.out;
  o << "network:    NPT " << options.variant << ", " << network.widths().to_string() << ", "
    << weights.parameter_count() << " parameters ("
    << (random_weights ? std::string("random, N(0, 0.02²)") : options.weights) << ")\n";
  o << "pair:       identity " << V << " vertices, pose " << Vp << " vertices\n";
  o << "threads:    " << thread_count() << "\n";

  using Clock = std::chrono::steady_clock;
  RowMatrixXf out;
  double seconds_per_pair_batch1 = 0.0;
  std::ostringstream machine;
  machine << std::fixed << std::setprecision(4);
  for (const int B : options.batches) {
    const RowMatrixXf identity = random_meshes(B, V, 1), pose = random_meshes(B, Vp, 2);
    network.run(identity, pose, out);  // warm-up: first touch of the buffers
    double timed = 0.0;
    int calls = 0;
    while (timed < options.seconds || calls < 2) {
      const auto start = Clock::now();
      network.run(identity, pose, out);
      timed += std::chrono::duration<double>(Clock::now() - start).count();
      ++calls;
    }
    const double per_pair = timed / (static_cast<double>(calls) * B);
    if (B == options.batches.front()) seconds_per_pair_batch1 = per_pair;
    o << std::fixed << std::setprecision(3) << "batch " << std::setw(3) << std::left << B
      << std::right << ": " << per_pair << " s per pair, " << std::setprecision(2) << 1.0 / per_pair
      << " pairs/s (" << calls << " calls, " << timed << " s)\n";
    machine << "pairs_per_s_batch" << B << "=" << 1.0 / per_pair << "\n";
  }
  const double rss = peak_rss_mb();
  o << std::fixed << std::setprecision(0) << "peak RSS:   " << rss << " MB\n";
  o << machine.str() << std::setprecision(4) << "seconds_per_pair=" << seconds_per_pair_batch1
    << "\n"
    << std::setprecision(0) << "peak_rss_mb=" << rss << "\n";
}

}  // namespace

void setup_bench_transfer(CLI::App& bench, Output& output) {
  auto options = std::make_shared<BenchTransferOptions>();
  CLI::App* command = bench.add_subcommand(
      "transfer", "NPT inference speed (default: full-width random weights, one 6890-vertex pair)");
  command->add_option("--weights", options->weights,
                      "NPT weights file instead of random full-width weights");
  command->add_option("--variant", options->variant, "original or maxpool")
      ->capture_default_str()
      ->check(one_of(transfer::kNptVariantNames));
  command->add_option("--vertices", options->vertices, "identity vertices per pair")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 22));
  command
      ->add_option("--pose-vertices", options->pose_vertices,
                   "pose vertices per pair (maxpool only; default: as --vertices)")
      ->check(CLI::Range(1, 1 << 22));
  command->add_option("--batch", options->batches, "batch sizes to measure (pairs per call)")
      ->capture_default_str()
      ->delimiter(',')
      ->check(CLI::Range(1, 1024));
  add_threads_option(*command, options->threads);
  command->add_option("--seconds", options->seconds, "how long to measure each batch size")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  command->callback([options, &output] { run_bench_transfer(*options, output); });
}

}  // namespace smplsynth::cli
