// smplsynth bench skeleton — the skeleton method on one pair of meshes: milliseconds per pair and
// per stage, with the oracle's binding (joint regression of both meshes, the skeleton's rotations,
// one skinning pass) or the seed's C.1 (two model fits, the rotations, bone heat, skinning); and
// with --batch, the time of B pairs side by side as `check` runs a split.
#include <array>
#include <chrono>
#include <iomanip>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "named_option.hpp"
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
  std::string binding = "oracle";
  int threads = 1;
  double seconds = 3.0;
  int batch = 0;  // 0: no batch timing
};

constexpr std::array<NamedValue<transfer::SkeletonBinding>, 2> kBindings{
    {{transfer::SkeletonBinding::kOracle, "oracle"}, {transfer::SkeletonBinding::kFitted, "fitted"}}};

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

// B copies of the pair as SkeletonTransfer::run takes them (B×3V each); seconds for one run.
double batch_seconds(const transfer::SkeletonTransfer& method, const body::BodyBatch& pair, int B) {
  const RowMatrixXf identity = pair.vertices.row(0).replicate(B, 1);
  const RowMatrixXf pose = pair.vertices.row(1).replicate(B, 1);
  RowMatrixXf out;
  const auto start = std::chrono::steady_clock::now();
  method.run(identity, pose, out);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void run_bench_skeleton(const BenchSkeletonOptions& options, Output& output) {
  set_thread_count(options.threads);
  const body::Model model = body::load_model_argument(options.model);
  const transfer::SkeletonBinding binding = parse_named(kBindings, options.binding, "--binding");
  const transfer::SkeletonTransfer method(model, binding);
  const body::BodyBatch pair = random_pair(model);
  const int V = model.vertex_count();
  const Eigen::Map<const RowMatrixXf> identity(pair.vertices.row(0).data(), V, 3);
  const Eigen::Map<const RowMatrixXf> pose(pair.vertices.row(1).data(), V, 3);

  // One pair on one thread, as run() gives each pair of a batch (the fit's small loops only wait
  // on a second thread).
  const int batch_threads = thread_count();
  const ScopedThreadCount one_thread(1);
  RowMatrixXf out = method.transfer(identity, pose);  // warm-up
  transfer::SkeletonStageSeconds stages;
  double timed = 0.0;
  std::int64_t pairs = 0;
  while (timed < options.seconds || pairs < 10) {
    const transfer::SkeletonStageSeconds before = stages;
    out = method.transfer(identity, pose, &stages);
    timed += (stages.joints - before.joints) + (stages.rotations - before.rotations) +
             (stages.binding - before.binding) + (stages.skinning - before.skinning);
    ++pairs;
  }
  const auto ms = [&](double seconds) { return 1e3 * seconds / double(pairs); };
  std::ostream& o = output.out;
  o << "model:      " << model.source() << " (V=" << V << ", J=" << model.joint_count() << ")\n"
    << "binding:    " << options.binding << "\n"
    << std::fixed << std::setprecision(3) << "per pair:   " << ms(timed) << " ms over " << pairs
    << " pairs, one thread\n"
    << "  joints    " << ms(stages.joints) << " ms\n"
    << "  rotations " << ms(stages.rotations) << " ms\n"
    << "  binding   " << ms(stages.binding) << " ms\n"
    << "  skinning  " << ms(stages.skinning) << " ms\n";
  if (options.batch > 0) {
    const ScopedThreadCount threads(batch_threads);
    o << std::setprecision(2) << "batch:      " << options.batch << " pairs side by side in "
      << batch_seconds(method, pair, options.batch) << " s on " << batch_threads << " threads\n";
  }
  o << std::setprecision(4) << "ms_per_pair=" << ms(timed) << "\n";
}

}  // namespace

void setup_bench_skeleton(CLI::App& bench, Output& output) {
  auto options = std::make_shared<BenchSkeletonOptions>();
  CLI::App* command = bench.add_subcommand(
      "skeleton",
      "The skeleton method on one pair of meshes of the model, one thread by default: "
      "milliseconds per pair and per stage (joints, rotations, binding, skinning)");
  command->add_option("--model", options->model, "SMPL model file instead of the default body");
  command->add_option("--binding", options->binding,
                      "oracle (the model's regressor and weights) or fitted (the seed's C.1: model "
                      "fits and bone heat)")
      ->capture_default_str()
      ->check(one_of(kBindings));
  command->add_option("--batch", options->batch,
                      "also time B pairs side by side, as check runs a split (e.g. 144)")
      ->check(CLI::Range(1, 100000));
  add_threads_option(*command, options->threads);
  command->add_option("--seconds", options->seconds, "how long to measure")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  command->callback([options, &output] { run_bench_skeleton(*options, output); });
}

}  // namespace smplsynth::cli
