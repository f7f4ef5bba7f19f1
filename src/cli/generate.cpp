// smplsynth generate — the main job: paired identity / pose / target meshes as HDF5 shards or a
// tree of mesh files, NPT's OBJ or 3D-CoreNet's animal PLY (docs/format.md).
#include "smplsynth/dataset/generate.hpp"

#include <csignal>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "app.hpp"
#include "commands.hpp"
#include "json_summary.hpp"
#include "mesh_inputs.hpp"
#include "mpi_job.hpp"
#include "named_option.hpp"
#include "plan_flags.hpp"
#include "scene_views.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/vertex_parts.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/progress.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/dataset/shard_writer.hpp"
#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/ranges/table.hpp"

namespace smplsynth::cli {
namespace {

struct GenerateCliOptions {
  std::string out;
  std::string model;
  std::vector<std::string> ranges;
  std::vector<std::string> poses_from;
  std::string smal_data;
  std::string preset, protocol;
  std::int64_t identities = -1, poses = -1, triplets = -1, shard_size = 1000;
  std::uint64_t seed = 0;
  int threads = 0;
  std::string layout = "h5";
  std::string obj_names = "id";
  bool shuffle_vertices = false;
  double pose_noise = 0.0;
  bool reject_intersecting = false;
  std::string compression = "none";
  std::string shard_range;
  bool resume = false, force = false, quiet = false, json = false;
  bool render = false;       // --render: passes of every triplet in DIR/renders (docs/format.md)
  ViewOptions render_views;  // --render-camera, --render-size, ...
};

// SIGINT asks the generator to stop after the shard it is writing; a second one kills.
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
  g_interrupted.store(true);
}

class InterruptScope {
 public:
  InterruptScope() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    action.sa_flags = SA_RESETHAND;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptScope() { sigaction(SIGINT, &previous_, nullptr); }

 private:
  struct sigaction previous_ {};
};

dataset::Plan plan_from(const GenerateCliOptions& options) {
  dataset::PlanRequest request;
  request.preset = parse_named(dataset::kPresetNames, options.preset, "--preset");
  request.protocol = options.protocol;
  request.ranges = options.ranges;
  request.poses_from = options.poses_from;
  request.smal_data = options.smal_data;
  request.identities = options.identities;
  request.poses = options.poses;
  request.triplets = options.triplets;
  request.shard_size = options.shard_size;
  request.seed = options.seed;
  request.layout = dataset::parse_layout(options.layout, "--layout");
  request.obj_names = parse_named(dataset::kObjNamesNames, options.obj_names, "--obj-names");
  request.shuffle_vertices = options.shuffle_vertices;
  request.pose_noise = options.pose_noise;
  request.reject_intersecting = options.reject_intersecting;
  request.compression = dataset::parse_compression(options.compression, "--compression");
  return make_plan_from_flags(request, options.model);
}

void print_summary(const GenerateCliOptions& options, const dataset::Plan& plan,
                   const dataset::GenerateResult& result, double seconds, Output& output) {
  const bool h5 = plan.layout == dataset::Layout::kH5;
  const char* unit = h5 ? "triplets" : "meshes";
  const double rate = seconds > 0 ? static_cast<double>(result.written) / seconds : 0.0;
  const double mb = static_cast<double>(result.bytes) / 1e6;
  if (options.json) {
    print_json(output.out, {{"out", options.out},
                            {"layout", options.layout},
                            {"unit", unit},
                            {"total", result.total},
                            {"written", result.written},
                            {"kept", result.kept},
                            {"bytes", result.bytes},
                            {"seconds", seconds},
                            {"per_second", rate},
                            {"mb_per_second", seconds > 0 ? mb / seconds : 0.0},
                            {"complete", !result.interrupted}});
  } else if (!options.quiet) {
    output.out << std::fixed << std::setprecision(1) << options.out << ": " << result.written << " "
               << unit << " written";
    if (result.kept > 0) output.out << ", " << result.kept << " kept";
    output.out << " (" << mb << " MB) in " << std::setprecision(2) << seconds
               << " s: " << std::setprecision(0) << rate << " " << unit << "/s, "
               << std::setprecision(1) << (seconds > 0 ? mb / seconds : 0.0) << " MB/s\n";
    for (std::size_t k = 0; k < result.poses_redrawn.size(); ++k) {
      const dataset::PoseSource& source = plan.pose_sources[k];
      if (source.motion) continue;
      output.out << "  " << source.name << ": " << result.poses_redrawn[k]
                 << " draws made again (a self-intersecting body) for " << source.count
                 << " poses\n";
    }
  }
}

// The joints each table bounds that the model lacks (SMPL's hand joints on SMPL+H), named once.
void note_dropped_joints(const dataset::Plan& plan, const body::Model& model, Output& output) {
  for (const dataset::PoseSource& source : plan.pose_sources) {
    if (source.motion) continue;
    const std::vector<std::string> dropped =
        ranges::resolve_table(source.table, model.arrays().joint_names, model.source()).dropped;
    if (dropped.empty()) continue;
    output.err << "note: " << source.name << " bounds joints " << model.source()
               << " does not have:";
    for (const std::string& joint : dropped)
      output.err << " " << joint;
    output.err << " (left out)\n";
  }
}

// --shard-range, checked against the plan; under mpirun the ranks share the shards themselves.
std::optional<dataset::ShardRange> shard_range_of(const GenerateCliOptions& options,
                                                  const dataset::Plan& plan,
                                                  const dataset::Communicator* ranks) {
  if (options.shard_range.empty()) return std::nullopt;
  if (ranks != nullptr && ranks->size() > 1)
    fail_usage("--shard-range",
               "is for job arrays without MPI; under mpirun each rank takes its share");
  return parsing_options([&] {
    return dataset::parse_shard_range(options.shard_range,
                                      static_cast<std::int64_t>(dataset::plan_shards(plan).size()));
  });
}

// What this process makes, for its progress bar: its piece's or its rank's samples, or all.
std::int64_t samples_made_here(const dataset::Plan& plan,
                               const dataset::GenerateOptions& generate) {
  if (dataset::is_mesh_tree(plan.layout)) return plan.identities * plan.poses;
  const std::vector<dataset::ShardSpan> spans = dataset::plan_shards(plan);
  const auto shards = static_cast<std::int64_t>(spans.size());
  dataset::ShardRange share = generate.shard_range.value_or(dataset::ShardRange{0, shards});
  if (generate.ranks != nullptr && generate.ranks->size() > 1)
    share = dataset::piece_of(shards, generate.ranks->rank(), generate.ranks->size());
  std::int64_t samples = 0;
  for (std::int64_t k = share.first; k < share.last; ++k)
    samples += spans[k].count;
  return samples;
}

// --render: each triplet's passes (render --from's picture: identity, pose and target side by
// side) as DIR/renders/SPLIT/SPLIT-00000K-VIEW.exr, after the dataset is complete.
void render_dataset(const GenerateCliOptions& options, const dataset::Plan& plan,
                    const body::Model& model, const Views& views, Output& output) {
  const std::vector<std::int32_t> part = body::vertex_parts(model.arrays().weights);
  std::int64_t total = 0;
  for (const dataset::SplitPlan& split : plan.splits)
    total += split.triplets * std::int64_t(views.names.size());
  Progress progress(output.err, !options.quiet && !options.json && stderr_is_terminal(), "renders",
                    total);
  for (const dataset::SplitPlan& split_plan : plan.splits) {
    if (split_plan.triplets == 0) continue;
    const dataset::DatasetSplit split = dataset::open_dataset_split(options.out, split_plan.name);
    const std::filesystem::path dir = std::filesystem::path(options.out) / "renders" / split.name;
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) fail(dir.string(), "cannot create the renders folder (" + error.message() + ")");
    for (std::int64_t row = 0; row < split.reader.num_samples(); ++row) {
      const std::vector<NamedMesh> meshes = triplet_meshes(split, row, model);
      const std::string name = meshes.front().name.substr(0, meshes.front().name.rfind('-'));
      render_views(views, meshes, part, body::body_axes(model.family()), dir, name, false);
      progress.advance(std::int64_t(views.names.size()));
    }
  }
  progress.finish();
  if (!options.quiet && !options.json)
    output.out << options.out << "/renders: " << total << " EXR files (" << views.width << "x"
               << views.height << ")\n";
}

void run_generate(GenerateCliOptions options, Output& output) {
  const std::unique_ptr<dataset::Communicator> ranks = join_mpi_job();
  // Rank 0 speaks for the job; the other ranks print only their own errors.
  if (ranks != nullptr && ranks->rank() != 0) {
    options.quiet = true;
    options.json = false;
  }
  set_thread_count(options.threads);
  dataset::Plan plan = plan_from(options);
  if (options.render && plan.layout != dataset::Layout::kH5)
    fail_usage("--render", std::string("renders the triplets of the h5 layout; --layout ")
                               .append(options.layout)
                               .append(" has none"));
  if (options.render && !options.shard_range.empty())
    fail_usage("--render",
               "needs the whole dataset, which a --shard-range piece is not; once "
               "`smplsynth manifest` has run, `generate --render --resume` renders it");
  const Views views = parsing_options(  // checked before any work
      [&] { return parse_views(options.render_views, "render-"); });
  const std::filesystem::path model_path = body::model_argument_path(options.model);
  const body::Model model = body::load_model(model_path);
  plan.model_sha256 = sha256_file(model_path);
  if (!options.quiet && !options.json) note_dropped_joints(plan, model, output);

  dataset::GenerateOptions generate;
  generate.out = options.out;
  generate.resume = options.resume;
  generate.force = options.force;
  generate.shard_range = shard_range_of(options, plan, ranks.get());
  generate.ranks = ranks.get();
  Progress progress(output.err, !options.quiet && !options.json && stderr_is_terminal(),
                    plan.layout == dataset::Layout::kH5 ? "triplets" : "meshes",
                    samples_made_here(plan, generate));
  generate.stop = &g_interrupted;
  generate.progress = [&](std::int64_t count) { progress.advance(count); };
  const InterruptScope interrupt_scope;
  const dataset::GenerateResult result = dataset::generate_dataset(plan, model, generate);
  progress.finish();
  print_summary(options, plan, result, progress.elapsed_seconds(), output);
  if (result.interrupted)
    throw Interrupted(join_context(
        options.out, "interrupted with " + std::to_string(result.written + result.kept) + " of " +
                         std::to_string(result.total) +
                         " done; run the same command with --resume to finish"));
  if (generate.shard_range && !options.quiet && !options.json)
    output.out << "shards " << to_string(*generate.shard_range)
               << " done; once every piece is: smplsynth manifest " << options.out << "\n";
  // The passes need the whole dataset: after the last rank's shards, on rank 0 only.
  if (options.render && (ranks == nullptr || ranks->rank() == 0))
    render_dataset(options, plan, model, views, output);
}

}  // namespace

void setup_generate(CLI::App& app, Output& output) {
  auto options = std::make_shared<GenerateCliOptions>();
  CLI::App* command = app.add_subcommand(
      "generate", "Make a dataset of identity / pose / target triplets (docs/format.md)");
  command->add_option("--out", options->out, "output folder")->required();
  command->add_option("--model", options->model,
                      "model: an SMPL-family file (.pkl, .npz), default-body (the default) or "
                      "default-animal");
  command->add_option("--ranges", options->ranges,
                      "pose-range table TABLE[+TABLE...][:COUNT] (a file or a shipped name; '+' "
                      "joins tables, e.g. npt-code+hands); repeat to take consecutive poses from "
                      "several tables (default: npt-code)");
  command->add_option("--poses-from", options->poses_from,
                      "poses from motion files, after the tables' poses: FILE.npz or a folder "
                      "(AMASS SMPL+H or SMPL-X npz), [:every=K][:range=a-b]; repeatable "
                      "(docs/ranges.md)");
  command->add_option("--preset", options->preset,
                      "npt: the NPT protocol (30 identities × 800 poses; train, test-seen and "
                      "test-unseen splits); npt-released: the same bodies drawn by the NPT "
                      "authors' own generator, bit for bit; smal: the animal benchmark (the "
                      "model's 41 toys × 600 poses of the smal table, 3D-CoreNet's splits and "
                      "test list; --model default-animal) (docs/protocols.md)")
      ->check(one_of(dataset::kPresetNames));
  command->add_option("--smal-data", options->smal_data,
                      "--preset smal: SMAL's data file (smal_CVPR2017_data.pkl), whose 41 "
                      "toys_betas are the identities, for --model smal_CVPR2017.pkl; the plan "
                      "records its SHA-256 (default: the default animal's own toys)");
  command->add_option("--protocol", options->protocol,
                      "the splits of a paper on NPT's data: npt, 3d-corenet, mapconnet, "
                      "x-dualnet or ff-ptnet (implies --preset npt when none is given); on the "
                      "animals: 3d-corenet-smal (implies --preset smal)");
  // Counts are usage: a count below 1 is refused here (exit 2), not read as "the default".
  command->add_option("--identities", options->identities, "identities (default 16; npt: 30)")
      ->check(positive_count());
  command->add_option("--poses", options->poses, "poses (default: the sum of the COUNTs, or 400)")
      ->check(positive_count());
  command->add_option("--triplets", options->triplets, "train triplets (default 1000; npt: 4000)")
      ->check(positive_count());
  command->add_option("--shard-size", options->shard_size, "triplets per shard")
      ->capture_default_str()
      ->check(positive_count());
  command->add_option("--seed", options->seed, "seed of every random draw")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{INT64_MAX}));
  add_threads_option(*command, options->threads);
  command
      ->add_option("--layout", options->layout,
                   "h5 (shards), npt-obj (id{i}_{p}.obj files) or ply-tree (toy_{i}_{p}.ply "
                   "files and animal_{split}_list, as 3D-CoreNet's SMAL loaders read them)")
      ->capture_default_str()
      ->check(one_of(dataset::kLayoutNames));
  command
      ->add_option("--obj-names", options->obj_names,
                   "npt-obj file names: id (id{i}_{p}.obj, as NPT's released data) or plain "
                   "({i}_{p}.obj, as the authors' generator and NPT's data.py)")
      ->capture_default_str()
      ->check(one_of(dataset::kObjNamesNames));
  command->add_flag("--shuffle-vertices", options->shuffle_vertices,
                    "store each mesh in a random vertex order, with its permutation");
  command
      ->add_option("--pose-noise", options->pose_noise,
                   "standard deviation (metres) of Gaussian noise on the pose mesh")
      ->capture_default_str();
  command->add_flag("--reject-intersecting", options->reject_intersecting,
                    "draw again each table pose whose body (the mean shape) intersects itself, "
                    "as `ranges validate` tests it; the manifest records how often");
  command->add_option("--compression", options->compression, "none or gzip (shuffle + deflate)")
      ->capture_default_str()
      ->check(one_of(dataset::kCompressionNames));
  command
      ->add_option("--shard-range", options->shard_range,
                   "write only some shards, for job arrays (docs/scale-out.md): A:B (shards A to "
                   "B-1), K/N (piece K of N) or slurm (from SLURM_ARRAY_TASK_ID/COUNT)")
      ->type_name("RANGE");
  command->add_flag("--resume", options->resume,
                    "continue an interrupted run: keep its complete shards, make the rest");
  command->add_flag("--force", options->force, "replace a dataset of another plan in --out");
  command->add_flag(
      "--render", options->render,
      "also write every triplet's render passes to DIR/renders/SPLIT/SPLIT-K-VIEW.exr "
      "(docs/format.md; views and size: the --render-* options)");
  add_view_options(*command, options->render_views, "render-");
  command->add_flag("--quiet", options->quiet, "no progress bar and no summary");
  command->add_flag("--json", options->json, "print the summary as JSON");
  command->callback([options, &output] { run_generate(*options, output); });
}

}  // namespace smplsynth::cli
