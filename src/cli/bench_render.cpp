// smplsynth bench render — milliseconds per view for the render passes (depth, normal, part,
// nearest vertex, object) of one posed default body, the budget being 20 ms at 512×512 on
// 2 threads (docs/render.md).
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <memory>
#include <ostream>
#include <vector>

#include "commands.hpp"
#include "named_option.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/vertex_parts.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/render/passes.hpp"

namespace smplsynth::cli {
namespace {

struct BenchRenderOptions {
  std::string model;
  int size = 512;
  int threads = 0;
  double seconds = 2.0;
  std::string method = "raster";
};

// A body with bent knees, hips and elbows, so that it occludes itself as a sample does.
RowMatrixXf bench_body(const body::Model& model) {
  Eigen::VectorXf pose = Eigen::VectorXf::Zero(3 * model.joint_count());
  pose(3 * 1 + 0) = -0.6f;   // left hip forward
  pose(3 * 4 + 0) = 0.9f;    // left knee
  pose(3 * 18 + 1) = -0.8f;  // left elbow
  pose(3 * 19 + 1) = 0.8f;   // right elbow
  return body::forward_body(model, Eigen::VectorXf::Zero(model.shape_count()), pose).vertices;
}

void run_bench_render(const BenchRenderOptions& options, Output& output) {
  set_thread_count(options.threads);
  const body::Model model = body::load_model_argument(options.model);
  const render::Method method = render::parse_method(options.method, "--method");
  const render::SceneObject object{bench_body(model), model.arrays().faces,
                                   body::vertex_parts(model.arrays().weights), 0};
  const render::Camera camera =
      render::fit_camera(render::View::kFront, object.vertices, options.size, options.size);

  using Clock = std::chrono::steady_clock;
  // One warm-up view (first touch of the buffers), then views for about `seconds`.
  render::Passes passes = render::render_passes(camera, std::span(&object, 1), method);
  std::vector<double> milliseconds;
  double timed = 0.0;
  while (timed < options.seconds) {
    const auto start = Clock::now();
    passes = render::render_passes(camera, std::span(&object, 1), method);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    milliseconds.push_back(1e3 * seconds);
    timed += seconds;
  }
  std::sort(milliseconds.begin(), milliseconds.end());
  std::int64_t covered = 0;
  for (int face : passes.frame.face)
    covered += face >= 0;

  std::ostream& o = output.out;
  o << "model:    " << model.source() << " (V=" << model.vertex_count()
    << ", F=" << model.face_count() << ")\n";
  o << "view:     " << options.size << "x" << options.size << " front, orthographic, " << covered
    << " pixels covered; passes depth, normal, part, vertex, object\n";
  o << "method:   " << options.method << "\nthreads:  " << thread_count() << "\n";
  o << std::fixed << std::setprecision(3) << "per view: median "
    << milliseconds[milliseconds.size() / 2] << " ms, min " << milliseconds.front() << " ms over "
    << milliseconds.size() << " views\n";
  o << "render_ms=" << milliseconds[milliseconds.size() / 2] << "\n";
}

}  // namespace

void setup_bench_render(CLI::App& bench, Output& output) {
  auto options = std::make_shared<BenchRenderOptions>();
  CLI::App* command = bench.add_subcommand(
      "render", "Render passes of one posed default body: milliseconds per view");
  command->add_option("--model", options->model, "SMPL model file instead of the default body");
  command->add_option("--size", options->size, "image side, pixels (square)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 14));
  command->add_option("--method", options->method, "raster or embree")
      ->capture_default_str()
      ->check(one_of(render::kMethodNames));
  add_threads_option(*command, options->threads);
  command->add_option("--seconds", options->seconds, "how long to measure")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  command->callback([options, &output] { run_bench_render(*options, output); });
}

}  // namespace smplsynth::cli
