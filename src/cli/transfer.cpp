// smplsynth transfer — pose transfer with the NPT network (smplsynth/transfer/npt_network.hpp) or
// the skeleton baseline (smplsynth/transfer/skeleton_transfer.hpp): one pair of meshes
// (--identity, --pose → --out mesh), or, with the network, every triplet of a generated dataset's
// split (--from DIR --split S → --out DIR2/S.h5 with the predictions and their PMD;
// docs/transfer.md).
#include <chrono>
#include <iomanip>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "json_summary.hpp"
#include "mesh_inputs.hpp"
#include "named_option.hpp"
#include "smplsynth/body/checked_mesh.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/model_topology.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/progress.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "smplsynth/transfer/dataset_transfer.hpp"
#include "smplsynth/transfer/npt_network.hpp"
#include "smplsynth/transfer/skeleton_transfer.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::cli {
namespace {

// How `transfer` moves the identity into the pose.
enum class TransferMethod { kNetwork, kSkeleton, kSkeletonFit };
constexpr std::array<NamedValue<TransferMethod>, 3> kTransferMethodNames{
    {{TransferMethod::kNetwork, "network"},
     {TransferMethod::kSkeleton, "skeleton"},
     {TransferMethod::kSkeletonFit, "skeleton-fit"}}};

struct TransferOptions {
  std::string method = "network";
  std::string model;
  std::string variant = "original";
  std::string weights;
  std::string identity;
  std::string pose;
  std::string from;
  std::string split;
  std::string out;
  int batch = 8;
  int threads = 0;
  bool quiet = false;
  bool json = false;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The identity in the pose mesh's pose, and how that was done (for the summary line).
struct PairResult {
  RowMatrixXf vertices;  // V×3, metres, the identity's vertex order
  std::string method;    // "NPT original (widths)", "the skeleton method (model)"
};

PairResult network_pair(transfer::NptNetwork& network, const TransferOptions& options,
                        const io::TriangleMesh& identity, const io::TriangleMesh& pose) {
  if (network.variant() == transfer::NptVariant::kOriginal &&
      identity.vertices.rows() != pose.vertices.rows())
    fail("transfer", "the original variant needs meshes with the same vertex count, but " +
                         options.identity + " has " + std::to_string(identity.vertices.rows()) +
                         " and " + options.pose + " has " + std::to_string(pose.vertices.rows()) +
                         "; --variant maxpool accepts different counts");
  return {network.transfer(identity.vertices, pose.vertices),
          "NPT " + options.variant + " (" + network.widths().to_string() + ")"};
}

// Seed C.1 (skeleton-fit), or the oracle that reads the model's own joints and weights
// (skeleton): both meshes must be in the model's topology.
PairResult skeleton_pair(const body::Model& model, const TransferOptions& options,
                         const io::TriangleMesh& identity, const io::TriangleMesh& pose) {
  body::require_model_topology(model, identity, options.identity);
  body::require_model_topology(model, pose, options.pose);
  const bool fitted = options.method == "skeleton-fit";
  const transfer::SkeletonTransfer method(
      model, fitted ? transfer::SkeletonBinding::kFitted : transfer::SkeletonBinding::kOracle);
  return {method.transfer(identity.vertices, pose.vertices),
          std::string(fitted ? "the seed's C.1 (fitted skeletons, bone heat" : "the skeleton oracle (the model's joints and weights") +
              "; " + (options.model.empty() ? "default body" : options.model) + ")"};
}

void transfer_pair(const TransferOptions& options, transfer::NptNetwork* network,
                   const body::Model* model, Output& output) {
  refuse_output_over_input("--out", options.out, {options.identity, options.pose});
  const auto start = std::chrono::steady_clock::now();
  const io::TriangleMesh identity = read_mesh_with_warnings(options.identity, output.err);
  const io::TriangleMesh pose = read_mesh_with_warnings(options.pose, output.err);
  const PairResult moved = network ? network_pair(*network, options, identity, pose)
                                   : skeleton_pair(*model, options, identity, pose);
  io::TriangleMesh result;
  result.vertices = moved.vertices;
  result.faces = identity.faces;  // the identity's topology, in its vertex order
  io::write_mesh(options.out, result);

  const double seconds = seconds_since(start);
  if (options.json) {
    print_json(output.out, {{"out", options.out},
                            {"vertices", identity.vertices.rows()},
                            {"faces", identity.faces.rows()},
                            {"method", options.method},
                            {"variant", options.variant},
                            {"seconds", seconds}});
  } else if (!options.quiet) {
    output.out << "transferred " << options.pose << " (" << pose.vertices.rows()
               << " vertices) onto " << options.identity << " (" << identity.vertices.rows()
               << " vertices, " << identity.faces.rows() << " faces) with " << moved.method
               << "; wrote " << options.out << " in " << std::fixed << std::setprecision(2)
               << seconds << " s\n";
  }
}

void transfer_dataset(const TransferOptions& options, transfer::NptNetwork& network,
                      Output& output) {
  const dataset::DatasetSplit split = dataset::open_dataset_split(options.from, options.split);
  // The dataset folder holds only what generate and verify know; predictions go elsewhere.
  std::error_code error;
  if (std::filesystem::equivalent(options.from, options.out, error))
    fail(options.out, "is the dataset folder; choose another folder for the predictions");
  std::filesystem::create_directories(options.out, error);
  if (error) fail(options.out, "cannot create the output folder (" + error.message() + ")");
  const std::filesystem::path file = std::filesystem::path(options.out) / (split.name + ".h5");
  const std::int64_t total = split.reader.num_samples();
  Progress progress(output.err, !options.quiet && !options.json && stderr_is_terminal(), "triplets",
                    total);
  transfer::SplitTransferRequest request;
  request.out = file;
  request.batch = options.batch;
  request.weights_name = options.weights;
  request.weights_sha256 = sha256_file(options.weights);
  request.progress = [&](std::int64_t count) { progress.advance(count); };
  const transfer::SplitTransferResult result = transfer::transfer_split(network, split, request);
  progress.finish();

  const double seconds = progress.elapsed_seconds();
  if (options.json) {
    print_json(output.out, {{"out", file.string()},
                            {"split", split.name},
                            {"triplets", result.triplets},
                            {"pmd_mean", result.pmd_mean},
                            {"seconds", seconds}});
  } else if (!options.quiet) {
    output.out << split.name << ": " << result.triplets << " triplets, mean PMD "
               << std::setprecision(4) << result.pmd_mean * 1e4 << " ×10⁻⁴ m²; wrote "
               << file.string() << " in " << std::fixed << std::setprecision(2) << seconds << " s ("
               << std::setprecision(1)
               << (seconds > 0 ? static_cast<double>(result.triplets) / seconds : 0.0)
               << " triplets/s)\n";
  }
}

void run_transfer(const TransferOptions& options, Output& output) {
  set_thread_count(options.threads);
  const transfer::NptVariant variant = transfer::parse_npt_variant(options.variant, "--variant");
  const bool skeleton =
      parse_named(kTransferMethodNames, options.method, "--method") != TransferMethod::kNetwork;
  const bool dataset_mode = !options.from.empty();
  // Names are checked before any work is done.
  if (!dataset_mode) {
    const auto out_format = io::mesh_format_of(options.out);
    if (!out_format || *out_format == io::MeshFormat::kOff)
      fail(options.out, "unknown output mesh extension; expected .obj or .ply");
  }
  if (skeleton) {
    const body::Model model = body::load_model_argument(options.model);
    transfer_pair(options, nullptr, &model, output);
    return;
  }
  transfer::NptNetwork network(transfer::load_npt_weights(options.weights), variant);
  if (dataset_mode)
    transfer_dataset(options, network, output);
  else
    transfer_pair(options, &network, nullptr, output);
}

}  // namespace

void setup_transfer(CLI::App& app, Output& output) {
  auto options = std::make_shared<TransferOptions>();
  CLI::App* command = app.add_subcommand(
      "transfer",
      "Pose transfer: the identity mesh in the pose mesh's pose, by the NPT network (one pair or "
      "a generated dataset's split) or by the skeleton baseline (one pair; docs/transfer.md)");
  command
      ->add_option("--method", options->method,
                   "network (NPT, needs --weights); skeleton-fit (the seed's C.1: the model fitted "
                   "to both meshes, bone-heat weights); or skeleton (an oracle: the model's own "
                   "joints and weights). Both skeleton methods need meshes in the model's topology")
      ->capture_default_str()
      ->check(one_of(kTransferMethodNames));
  CLI::Option* model = command->add_option(
      "--model", options->model, "with --method skeleton or skeleton-fit: the model (default: the built-in body)");
  command->add_option("--variant", options->variant, "network variant: original or maxpool")
      ->capture_default_str()
      ->check(one_of(transfer::kNptVariantNames));
  CLI::Option* weights = command->add_option(
      "--weights", options->weights,
      "NPT weights: a PyTorch checkpoint (torch.save(state_dict), legacy or zip) or smplsynth "
      "HDF5 weights");
  CLI::Option* identity =
      command->add_option("--identity", options->identity, "identity mesh (.obj, .ply or .off)");
  CLI::Option* pose =
      command->add_option("--pose", options->pose, "pose mesh (.obj, .ply or .off)");
  CLI::Option* from = command->add_option(
      "--from", options->from, "a dataset folder made by `smplsynth generate` (layout h5)");
  CLI::Option* split = command->add_option("--split", options->split,
                                           "the dataset's split to run (train, test-seen, ...)");
  command
      ->add_option("--out", options->out,
                   "output mesh (.obj or .ply: the identity's faces and vertex order); with "
                   "--from, a folder that receives SPLIT.h5")
      ->required();
  command->add_option("--batch", options->batch, "with --from: triplets per network call")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  add_threads_option(*command, options->threads);
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->add_flag("--json", options->json, "print the summary as JSON");
  // Two modes: a pair of meshes, or a dataset's split; each needs its own options and no other's.
  identity->needs(pose)->excludes(from)->excludes(split);
  pose->needs(identity)->excludes(from)->excludes(split);
  from->needs(split);
  split->needs(from);
  command->callback([options, model, weights, from, &output] {
    if (options->identity.empty() && options->from.empty())
      throw CLI::RequiredError("--identity and --pose, or --from and --split");
    const bool skeleton = options->method != "network";
    const std::string method = "--method " + options->method;
    if (!skeleton && weights->count() == 0)
      throw CLI::RequiredError("--weights (the network's; or --method skeleton-fit)");
    if (skeleton && weights->count() > 0)
      throw CLI::ValidationError("--weights", method + " uses no weights");
    if (skeleton && from->count() > 0)
      throw CLI::ValidationError(
          "--from", method + " runs one pair; `smplsynth check` scores it on a dataset");
    if (!skeleton && model->count() > 0)
      throw CLI::ValidationError("--model", "only the skeleton methods use a model");
    run_transfer(*options, output);
  });
}

}  // namespace smplsynth::cli
