// smplsynth bench skeleton — the skeleton baseline (seed C.1) on one pair of meshes: milliseconds
// per pair (joint regression of both meshes, the skeleton's rotations, one skinning pass).
#include <chrono>
#include <iomanip>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/transfer/skeleton_transfer.hpp"

namespace smplsynth::cli {
namespace {

struct BenchSkeletonOptions {
  std::string model;
  int threads = 1;
  double seconds = 3.0;
};

// Two bodies of the model with random shapes (betas in ±2) and poses (every angle in ±0.4 rad):
// row 0 the identity mesh, row 1 the pose mesh.
body::BodyBatch random_pair(const body::Model& model) {
  RowMatrixXf betas(2, model.shape_count()), pose(2, 3 * model.joint_count());
  RandomStream random(0, "bench-skeleton", 0);
  for (Eigen::Index i = 0; i < betas.size(); ++i)
    betas.data()[i] = static_cast<float>(random.uniform(-2, 2));
  for (Eigen::Index i = 0; i < pose.size(); ++i)
    pose.data()[i] = static_cast<float>(random.uniform(-0.4, 0.4));
  return body::forward_batch(model, betas, pose);
}

void run_bench_skeleton(const BenchSkeletonOptions& options, Output& output) {
  set_thread_count(options.threads);
  const body::Model model = body::load_model_argument(options.model);
  const transfer::SkeletonTransfer method(model);
  const body::BodyBatch pair = random_pair(model);
  const int V = model.vertex_count();
  const Eigen::Map<const RowMatrixXf> identity(pair.vertices.row(0).data(), V, 3);
  const Eigen::Map<const RowMatrixXf> pose(pair.vertices.row(1).data(), V, 3);

  using Clock = std::chrono::steady_clock;
  RowMatrixXf out = method.transfer(identity, pose);  // warm-up
  double timed = 0.0;
  std::int64_t pairs = 0;
  while (timed < options.seconds || pairs < 10) {
    const auto start = Clock::now();
    out = method.transfer(identity, pose);
    timed += std::chrono::duration<double>(Clock::now() - start).count();
    ++pairs;
  }
  std::ostream& o = output.out;
  o << "model:      " << model.source() << " (V=" << V << ", J=" << model.joint_count() << ")\n"
    << "threads:    " << thread_count() << "\n"
    << std::fixed << std::setprecision(3) << "per pair:   " << 1e3 * timed / pairs << " ms over "
    << pairs << " pairs\n"
    << std::setprecision(4) << "ms_per_pair=" << 1e3 * timed / pairs << "\n";
}

}  // namespace

void setup_bench_skeleton(CLI::App& bench, Output& output) {
  auto options = std::make_shared<BenchSkeletonOptions>();
  CLI::App* command = bench.add_subcommand(
      "skeleton",
      "The skeleton baseline (seed C.1) on one pair of meshes of the model, one thread by "
      "default: joint regression, the skeleton's rotations, one skinning pass");
  command->add_option("--model", options->model, "SMPL model file instead of the default body");
  add_threads_option(*command, options->threads);
  command->add_option("--seconds", options->seconds, "how long to measure")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  command->callback([options, &output] { run_bench_skeleton(*options, output); });
}

}  // namespace smplsynth::cli
