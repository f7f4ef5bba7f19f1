// smplsynth bench generate — dataset generation throughput (triplets/s into HDF5 shards, or
// meshes/s into an npt-obj tree), measured end to end including every file's sync to disk. For
// npt-obj it also gives the rate at which the meshes were handed to the kernel (the page cache),
// which is what a generator that never syncs, like the NPT authors', measures of itself.
#include <unistd.h>

#include <chrono>
#include <iomanip>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "named_option.hpp"
#include "plan_flags.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/dataset/generate.hpp"

namespace smplsynth::cli {
namespace {

struct BenchGenerateOptions {
  std::string layout = "h5";
  std::int64_t count = 0;  // 0: 4000 triplets (h5) or 2000 meshes (npt-obj)
  int threads = 0;
  std::string out = "/tmp";
  std::string model;
  std::string compression = "none";
};

// A scratch folder under `parent`, removed with everything in it when the object goes away.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::filesystem::path& parent) {
    std::string pattern = (parent / "smplsynth-bench-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      fail(parent.string(), "cannot make a scratch folder for the benchmark");
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

void run_bench_generate(const BenchGenerateOptions& options, Output& output) {
  set_thread_count(options.threads);
  const dataset::Layout layout = dataset::parse_layout(options.layout, "--layout");
  const bool h5 = layout == dataset::Layout::kH5;
  const std::int64_t count = options.count > 0 ? options.count : (h5 ? 4000 : 2000);
  dataset::PlanRequest request;
  request.layout = layout;
  request.compression = dataset::parse_compression(options.compression, "--compression");
  if (h5) {
    request.triplets = count;
  } else {
    // count meshes: identities × 400 poses, the last identity's poses cut short by --poses.
    request.poses = std::min<std::int64_t>(count, 400);
    request.identities = (count + request.poses - 1) / request.poses;
    request.ranges = {"npt-code:" + std::to_string(request.poses)};
  }
  dataset::Plan plan = make_plan_from_flags(request, options.model);
  const std::filesystem::path model_path = body::model_argument_path(options.model);
  const body::Model model = body::load_model(model_path);
  plan.model_sha256 = sha256_file(model_path);

  const ScratchFolder scratch(options.out);
  dataset::GenerateOptions generate;
  generate.out = scratch.path() / "dataset";
  using Clock = std::chrono::steady_clock;
  ::sync();  // start from a clean page cache: earlier writes do not throttle this run
  const Clock::time_point start = Clock::now();
  Clock::time_point last_mesh = start;  // npt-obj reports progress once a batch is written
  generate.progress = [&last_mesh](std::int64_t) { last_mesh = Clock::now(); };
  const dataset::GenerateResult result = dataset::generate_dataset(plan, model, generate);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

  const char* unit = h5 ? "triplets" : "meshes";
  std::ostream& o = output.out;
  o << "model:      " << model.source() << " (V=" << model.vertex_count() << ")\n";
  o << "layout:     " << options.layout << " (" << options.compression << "), into "
    << scratch.path().string() << "\n";
  o << "threads:    " << thread_count() << "\n";
  o << std::fixed << std::setprecision(2) << "made:       " << result.written << " " << unit << ", "
    << static_cast<double>(result.bytes) / 1e6 << " MB in " << seconds << " s ("
    << static_cast<double>(result.bytes) / 1e6 / seconds << " MB/s)\n";
  if (!h5) {
    const double written = std::chrono::duration<double>(last_mesh - start).count();
    o << "written:    " << written << " s until the last mesh was written, " << seconds - written
      << " s more until the lists were written and all synced to disk\n";
    o << "written_meshes_per_s="
      << static_cast<std::int64_t>(static_cast<double>(result.written) / written) << "\n";
  }
  o << unit << "_per_s=" << static_cast<std::int64_t>(static_cast<double>(result.written) / seconds)
    << "\n";
}

}  // namespace

void setup_bench_generate(CLI::App& bench, Output& output) {
  auto options = std::make_shared<BenchGenerateOptions>();
  CLI::App* command = bench.add_subcommand(
      "generate", "Dataset generation throughput on the default body, files synced to disk");
  command->add_option("--layout", options->layout, "h5 (triplets/s) or npt-obj (meshes/s)")
      ->capture_default_str()
      ->check(one_of(dataset::kLayoutNames));
  command
      ->add_option("--count", options->count,
                   "triplets (h5, default 4000) or meshes (npt-obj, default 2000)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 32));
  add_threads_option(*command, options->threads);
  command->add_option("--out", options->out, "folder to write the scratch dataset in")
      ->capture_default_str();
  command->add_option("--model", options->model, "SMPL model file (default: the built-in body)");
  command->add_option("--compression", options->compression, "none or gzip")
      ->capture_default_str()
      ->check(one_of(dataset::kCompressionNames));
  command->callback([options, &output] { run_bench_generate(*options, output); });
}

}  // namespace smplsynth::cli
