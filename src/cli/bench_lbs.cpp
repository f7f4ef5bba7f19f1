// smplsynth bench lbs — forward-pass throughput in bodies per second.
#include <chrono>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>

#include "commands.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/random_model.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/threading.hpp"

namespace smplsynth::cli {
namespace {

struct BenchLbsOptions {
  std::string model;
  int batch = 64;
  int threads = 0;
  double seconds = 3.0;
};

// Random parameters like a sampler's: betas in ±2, joint angles in ±0.5 rad.
void fill_parameters(std::uint64_t round, RowMatrixXf& betas, RowMatrixXf& pose,
                     RowMatrixXf& transl) {
  RandomStream random(round, "bench-lbs", 0);
  for (Eigen::Index i = 0; i < betas.size(); ++i)
    betas.data()[i] = float(random.uniform(-2, 2));
  for (Eigen::Index i = 0; i < pose.size(); ++i)
    pose.data()[i] = float(random.uniform(-0.5, 0.5));
  for (Eigen::Index i = 0; i < transl.size(); ++i)
    transl.data()[i] = float(random.uniform(-1, 1));
}

void run_bench_lbs(const BenchLbsOptions& options, Output& output) {
  set_thread_count(options.threads);
  const body::Model model =
      options.model.empty() ? body::make_random_model() : body::load_model(options.model);
  const int B = options.batch;
  RowMatrixXf betas(B, model.shape_count()), pose(B, 3 * model.joint_count()), transl(B, 3);
  body::ForwardPass pass(model);
  body::BodyBatch out;

  using Clock = std::chrono::steady_clock;
  // Warm up (first-touch of the buffers), then time whole batches for about `seconds`; the
  // parameters change every round but are made outside the timed region.
  fill_parameters(0, betas, pose, transl);
  pass.run(betas, pose, transl, out);
  double timed = 0.0;
  std::int64_t rounds = 0;
  while (timed < options.seconds) {
    fill_parameters(static_cast<std::uint64_t>(rounds + 1), betas, pose, transl);
    const auto start = Clock::now();
    pass.run(betas, pose, transl, out);
    timed += std::chrono::duration<double>(Clock::now() - start).count();
    ++rounds;
  }
  const double bodies_per_s = static_cast<double>(rounds) * B / timed;
  std::ostream& o = output.out;
  o << "model:      " << model.source() << " (V=" << model.vertex_count()
    << ", K=" << model.shape_count() << ", pose blend " << (model.has_pose_blend() ? "on" : "off")
    << ")\n";
  o << "batch:      " << B << "\nthreads:    " << thread_count() << "\n";
  o << std::fixed << std::setprecision(3) << "per batch:  " << 1e3 * timed / rounds << " ms over "
    << rounds << " batches\n";
  o << "bodies_per_s=" << static_cast<std::int64_t>(bodies_per_s) << "\n";
}

}  // namespace

void setup_bench_lbs(CLI::App& bench, Output& output) {
  auto options = std::make_shared<BenchLbsOptions>();
  CLI::App* command = bench.add_subcommand(
      "lbs", "Forward-pass throughput (default: a random model of SMPL size, dense posedirs)");
  command->add_option("--model", options->model, "SMPL model file instead of the random model");
  command->add_option("--batch", options->batch, "bodies per call")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 16));
  add_threads_option(*command, options->threads);
  command->add_option("--seconds", options->seconds, "how long to measure")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  command->callback([options, &output] { run_bench_lbs(*options, output); });
}

}  // namespace smplsynth::cli
