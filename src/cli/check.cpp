// smplsynth check — pose-transfer methods checked end to end against a generated dataset's ground
// truth (smplsynth/transfer/check.hpp): the seed's Table 4 per split (the identity unchanged, the
// skeleton baseline, the max-pool network and the checked network when given), three PMD
// conventions, D.3's identities with details, error maps, vertex-order invariance and pose-noise
// robustness; a Markdown report, JSON, and pictures (docs/transfer.md).
#include "smplsynth/transfer/check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <sstream>

#include "check_viewer.hpp"
#include "commands.hpp"
#include "mesh_inputs.hpp"
#include "named_option.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/model_topology.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/progress.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/protocol.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/render/error_map.hpp"
#include "smplsynth/render/mesh_sheet.hpp"
#include "smplsynth/render/transfer_sheet.hpp"
#include "smplsynth/transfer/check_report.hpp"
#include "smplsynth/transfer/metrics.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::cli {
namespace {

struct CheckCliOptions {
  std::string weights;
  std::string variant{transfer::to_string(transfer::NptVariant::kOriginal)};
  std::string maxpool_weights;
  std::string data;
  std::string model;
  std::string identity_meshes;
  std::vector<std::string> splits;  // empty: every split of the dataset but train
  std::vector<double> noise_cm{0.0, 0.5, 1.0, 2.0};
  std::vector<double> detail_cm{0.5, 2.0};
  std::string report;
  std::vector<std::string> view_triplets;  // SPLIT:N, beside each split's worst, median and best
  int sheet_pairs = 2;
  int batch = 8;
  int threads = 0;
  std::uint64_t seed = 0;
  bool quiet = false;
  bool json = false;
};

constexpr const char* kMarkdownName = "check.md";
constexpr const char* kJsonName = "check.json";
constexpr const char* kPageName = "index.html";
constexpr const char* kSheetName = "contact_sheet.png";
constexpr const char* kIdentitySheetName = "identity_meshes.png";

const Eigen::Vector3f kIdentityColour(0.45f, 0.62f, 0.90f);
const Eigen::Vector3f kPoseColour(0.45f, 0.80f, 0.50f);
const Eigen::Vector3f kNetworkColour(0.95f, 0.65f, 0.30f);
const Eigen::Vector3f kSkeletonColour(0.70f, 0.55f, 0.85f);

transfer::CheckedNetwork describe(const std::string& weights, const transfer::NptNetwork& network) {
  return {weights, sha256_file(weights), network.variant(), network.widths().to_string()};
}

FaceMatrix faces_of(const dataset::DatasetSplit& split) {
  const std::vector<std::int32_t> faces = split.reader.faces();
  return Eigen::Map<const FaceMatrix>(faces.data(), static_cast<Eigen::Index>(faces.size() / 3), 3);
}

// The model the dataset was made with: --model, or the built-in body; refused when its SHA-256 is
// not the one the dataset records.
body::Model dataset_model(const CheckCliOptions& options, const dataset::DatasetSplit& split) {
  const std::filesystem::path path = body::model_argument_path(options.model);
  const std::string made_with =
      dataset::plan_from_json(split.reader.plan_json(), split.reader.path().string()).model_sha256;
  if (const std::string digest = sha256_file(path); digest != made_with)
    fail(options.model.empty() ? "the built-in default body" : options.model,
         "not the model of " + options.data + " (SHA-256 " + digest.substr(0, 12) +
             "…, the dataset was made with " + made_with.substr(0, 12) +
             "…); pass that model as --model");
  return body::load_model(path);
}

// A contact-sheet row's label: "test-seen, worst 1: sample 12, identity (3, 17), pose mesh
// (5, 2), PMD 7.63e-4 m²", the words and figures of check.md's table of worst pairs (which
// writes that PMD ×10⁴: 7.63).
std::string sheet_label(const std::string& split, const char* ranking, std::size_t rank,
                        const transfer::ScoredTriplet& t) {
  char pmd[32];
  std::snprintf(pmd, sizeof pmd, "%.2fe-4", t.pmd * 1e4);
  std::ostringstream label;
  label << split << ", " << ranking << " " << rank + 1 << ": sample " << t.sample << ", identity ("
        << t.triplet[0] << ", " << t.triplet[1] << "), pose mesh (" << t.triplet[2] << ", "
        << t.triplet[3] << "), PMD " << pmd << " m²";
  return label.str();
}

// The view of the sheets' pictures, in the body's terms: a person from the front, an animal (the
// SMAL family, long rather than tall) from its side.
render::View sheet_view(const body::Model& model) {
  return model.family() == body::ModelFamily::kSmal ? render::View::kSide : render::View::kFront;
}

// The best and the worst `pairs` triplets of every split, rerun for their meshes.
void write_sheet(const std::filesystem::path& path, transfer::NptNetwork& network,
                 const std::vector<dataset::DatasetSplit>& splits,
                 const std::vector<transfer::SplitCheck>& checks, int pairs,
                 const body::Model& model) {
  std::vector<render::TransferSheetRow> rows;
  for (std::size_t s = 0; s < splits.size(); ++s) {
    const transfer::PmdSummary& summary = checks[s].method(transfer::kNetworkMethod).pmd;
    for (const auto& [ranking, ranked] :
         {std::pair{"best", &summary.best}, std::pair{"worst", &summary.worst}})
      for (std::size_t r = 0; r < std::min<std::size_t>(pairs, ranked->size()); ++r) {
        const transfer::ScoredTriplet& t = (*ranked)[r];
        transfer::TripletMeshes m = transfer::transfer_triplet(network, splits[s], t.sample);
        rows.push_back({std::move(m.identity), std::move(m.pose), std::move(m.prediction),
                        std::move(m.target), sheet_label(checks[s].split, ranking, r, t)});
      }
  }
  render::TransferSheetOptions options;
  options.view = sheet_view(model);
  options.axes = body::body_axes(model.family());
  render::write_transfer_sheet(path, rows, faces_of(splits.front()), options);
}

// An error map's title: "test-seen, mean error per vertex: NPT original (weights/x.pt)", the
// method's label in check.md without its Markdown.
std::string error_map_title(const transfer::CheckReport& report,
                            const transfer::SplitCheck& split) {
  std::string label = transfer::subject_of(report.methods).label;
  std::erase(label, '`');
  return split.split + ", mean error per vertex: " + label;
}

// Per split, the error map as a coloured PLY of the rest mesh and a front/back picture, all on
// one ramp from the smallest per-vertex mean error of any split to the largest (errors spread
// over the whole body would otherwise colour it all alike).
void write_error_maps(const std::filesystem::path& dir, const body::Model& model,
                      transfer::CheckReport& report) {
  render::ErrorRamp ramp{INFINITY, 0.0};
  for (const transfer::SplitCheck& split : report.splits) {
    ramp.low = std::min(ramp.low, split.error_map.mean_error.minCoeff());
    ramp.high = std::max(ramp.high, split.error_map.mean_error.maxCoeff());
  }
  if (!(ramp.low < ramp.high)) return;  // an even error: a map of one colour says nothing
  report.error_map_low = ramp.low;
  report.error_map_high = ramp.high;
  const body::ModelArrays& a = model.arrays();
  for (transfer::SplitCheck& split : report.splits) {
    const transfer::ErrorMapFiles files{"error_map_" + split.split + ".ply",
                                        "error_map_" + split.split + ".png"};
    io::VertexAttributes colours;
    colours.colours = render::vertex_error_colours(split.error_map.mean_error, ramp);
    io::export_mesh(dir / files.ply, {a.v_template, a.faces}, colours);
    render::write_error_map_picture(dir / files.png, a.v_template, a.faces,
                                    split.error_map.mean_error, ramp,
                                    error_map_title(report, split), 256, 400,
                                    body::body_axes(model.family()));
    split.error_map.files = files;
  }
}

// The mesh files of --identity-meshes (.obj, .ply, .off), sorted by name. A name with a mesh's
// extension that is no regular file (a FIFO, a device, a folder, a link to nothing) is refused,
// not skipped: the user put it among the meshes, and a check without it would pass unnoticed.
std::vector<std::filesystem::path> identity_mesh_files(const std::string& dir) {
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error))
    fail(dir, "--identity-meshes: expected a folder of .obj, .ply or .off meshes");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!io::mesh_format_of(entry.path())) continue;
    if (!entry.is_regular_file(error)) {
      const bool dangling = entry.is_symlink(error) && !entry.exists(error);
      fail(entry.path().string(), std::string("--identity-meshes: ") +
                                      (dangling ? "a link to nothing" : "not a regular file") +
                                      "; expected a mesh file");
    }
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) fail(dir, "--identity-meshes: no .obj, .ply or .off mesh in the folder");
  return files;
}

// The identity meshes' rows in identity_meshes.png: the first few meshes', so that the sheet stays
// a picture (and within the rasteriser's largest side) however many meshes the folder holds.
constexpr std::size_t kSheetIdentityMeshes = 8;

// Reads every mesh of --identity-meshes once, one at a time, to refuse a bad one (its topology not
// the model's) before any work is done; warnings are printed here, once.
void check_identity_meshes_readable(const std::vector<std::filesystem::path>& files,
                                    const body::Model& model, std::ostream& warnings) {
  for (const std::filesystem::path& file : files)
    body::require_model_topology(model, read_mesh_with_warnings(file, warnings), file.string());
}

// Every mesh of --identity-meshes onto the pose meshes of the first `pairs` triplets of the
// first split: the report's rows, the sheet's and the viewer's (the first pair of each mesh the
// sheet shows, in `viewed`). The meshes are read again one at a time, so memory holds one mesh
// and the sheet's cells, whatever the folder's size.
void check_identity_meshes(const CheckCliOptions& options, const transfer::CheckMethods& methods,
                           const std::vector<std::filesystem::path>& files,
                           const dataset::DatasetSplit& split, const body::Model& model,
                           transfer::CheckReport& report, std::vector<IdentityMeshView>& viewed) {
  const render::View view = sheet_view(model);
  const std::int64_t pairs =
      std::min<std::int64_t>(std::max(options.sheet_pairs, 1), split.reader.num_samples());
  std::vector<std::vector<render::SheetCell>> cells;
  std::ostringstream warned_before;
  for (std::size_t m = 0; m < files.size(); ++m) {
    const io::TriangleMesh mesh = read_mesh_with_warnings(files[m], warned_before);
    for (std::int64_t sample = 0; sample < pairs; ++sample) {
      const transfer::UserTransfer out =
          transfer::transfer_user_identity(methods, mesh.vertices, split, sample);
      const dataset::TripletBlock ids = dataset::read_triplets(split, sample, 1);
      transfer::IdentityMeshRow& row = report.identity_meshes.emplace_back();
      row.mesh = files[m].filename().string();
      row.split = split.name;
      row.sample = sample;
      row.pose_mesh = {ids.triplet(0, 2), ids.triplet(0, 3)};
      row.skeleton_moved = transfer::mesh_errors(out.skeleton, mesh.vertices).mean_vertex_error;
      if (out.network)
        row.network_vs_skeleton =
            transfer::mesh_errors(*out.network, out.skeleton).mean_vertex_error;
      if (m < kSheetIdentityMeshes && sample == 0 && !options.report.empty())
        viewed.push_back({row.mesh, split.name, sample, mesh.vertices, out.pose, out.skeleton,
                          out.network});
      if (m < kSheetIdentityMeshes)
        cells.push_back({{mesh.vertices, {kIdentityColour}, view},
                         {out.pose, {kPoseColour}, view},
                         {out.network ? *out.network : out.skeleton,
                          {out.network ? kNetworkColour : kSkeletonColour},
                          view},
                         {out.skeleton, {kSkeletonColour}, view}});
    }
  }
  if (!options.report.empty() && options.sheet_pairs > 0) {
    render::SheetOptions sheet;
    sheet.axes = body::body_axes(model.family());
    render::write_mesh_sheet(std::filesystem::path(options.report) / kIdentitySheetName, cells,
                             faces_of(split), sheet);
    report.identity_sheet = kIdentitySheetName;
    report.identity_sheet_meshes = static_cast<std::int64_t>(std::min(files.size(), kSheetIdentityMeshes));
  }
}

// The learning curve that came with the weights: beside W.pt, W.curve.csv, else the training
// run's curve.csv or eval.csv (tools/npt/train.py) in the same folder; nullopt when there is none
// (or no weights). Error naming the file and line for one that is not such a table.
std::optional<transfer::LearningCurve> learning_curve_of(const std::string& weights) {
  if (weights.empty()) return std::nullopt;
  const std::filesystem::path w(weights);
  std::filesystem::path file;
  for (const std::filesystem::path& candidate :
       {w.parent_path() / (w.stem().string() + ".curve.csv"), w.parent_path() / "curve.csv",
        w.parent_path() / "eval.csv"}) {
    std::error_code error;
    if (std::filesystem::is_regular_file(candidate, error)) {
      file = candidate;
      break;
    }
  }
  if (file.empty()) return std::nullopt;
  const std::vector<std::byte> bytes = io::read_file_bytes(file);
  std::istringstream text(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  transfer::LearningCurve curve;
  curve.file = file.string();
  std::string line;
  std::getline(text, line);
  std::vector<std::string> columns;
  std::string cell;
  for (std::istringstream header(line); std::getline(header, cell, ',');)
    columns.push_back(cell);
  for (std::size_t c = 2; c < columns.size(); ++c) {
    const std::string& name = columns[c];
    if (!name.starts_with("pmd_") || !name.ends_with("_x1e4"))
      fail(curve.file + ":1", "column '" + name + "': expected pmd_<split>_x1e4");
    curve.splits.push_back(name.substr(4, name.size() - 9));
  }
  if (columns.size() < 3 || columns[0] != "step")
    fail(curve.file + ":1", "expected the header step,seconds,pmd_<split>_x1e4,...");
  curve.pmd.resize(curve.splits.size());
  for (int row = 2; std::getline(text, line); ++row) {
    if (line.empty() || line == "\r") continue;
    std::vector<double> values;
    try {
      for (std::istringstream cells(line); std::getline(cells, cell, ',');)
        values.push_back(std::stod(cell));
    } catch (const std::exception&) {
      fail(curve.file + ":" + std::to_string(row), "expected numbers");
    }
    if (values.size() != columns.size() || !std::all_of(values.begin(), values.end(), [](double v) {
          return std::isfinite(v) && v > 0;
        }))
      fail(curve.file + ":" + std::to_string(row),
           "expected " + std::to_string(columns.size()) + " positive numbers");
    curve.steps.push_back(static_cast<std::int64_t>(values[0]));
    for (std::size_t s = 0; s < curve.splits.size(); ++s)
      curve.pmd[s].push_back(values[2 + s] * 1e-4);
  }
  if (curve.steps.empty()) fail(curve.file, "no evaluations");
  return curve;
}

// --split's default: the dataset's test splits, every split but train (those the plan has).
std::vector<std::string> test_splits(const dataset::Plan& plan) {
  std::vector<std::string> names;
  for (const dataset::SplitPlan& split : plan.splits)
    if (split.name != "train" && split.triplets > 0) names.push_back(split.name);
  if (names.empty())
    fail("--split", "the dataset has no split but train; name the splits to check");
  return names;
}

transfer::CheckedProtocol protocol_of(const dataset::Plan& plan) {
  if (plan.protocol.empty()) return {};
  const dataset::Protocol& protocol = dataset::find_protocol(plan.protocol);
  return {protocol.name, protocol.paper, protocol.pmd == dataset::PmdConvention::kScaleNormalised};
}

void run_check(const CheckCliOptions& options, Output& output) {
  const auto start = std::chrono::steady_clock::now();
  set_thread_count(options.threads);
  // 1. Everything named is opened and checked before any work is done.
  const dataset::Plan plan = dataset::read_dataset_plan(options.data);
  std::vector<dataset::DatasetSplit> splits;
  for (const std::string& name : options.splits.empty() ? test_splits(plan) : options.splits)
    splits.push_back(dataset::open_dataset_split(options.data, name));
  const body::Model model = dataset_model(options, splits.front());
  std::unique_ptr<transfer::NptNetwork> network, maxpool;
  if (!options.weights.empty())
    network = std::make_unique<transfer::NptNetwork>(
        transfer::load_npt_weights(options.weights),
        transfer::parse_npt_variant(options.variant, "--variant"));
  if (!options.maxpool_weights.empty())
    maxpool = std::make_unique<transfer::NptNetwork>(
        transfer::load_npt_weights(options.maxpool_weights), transfer::NptVariant::kMaxPool);
  std::vector<std::filesystem::path> mesh_files;
  if (!options.identity_meshes.empty()) {
    mesh_files = identity_mesh_files(options.identity_meshes);
    check_identity_meshes_readable(mesh_files, model, output.err);
  }
  std::vector<ViewedTriplet> viewed;
  for (const std::string& text : options.view_triplets)
    viewed.push_back(parse_viewed_triplet(text));
  check_viewed_triplets(viewed, splits);
  std::error_code error;
  if (!options.report.empty()) {
    std::filesystem::create_directories(options.report, error);
    if (error) fail(options.report, "cannot create the report folder (" + error.message() + ")");
  }

  // 2. The checks, split by split.
  const transfer::SkeletonTransfer skeleton(model);
  const transfer::SkeletonTransfer skeleton_fit(model, transfer::SkeletonBinding::kFitted);
  const transfer::CheckMethods methods{skeleton,        network.get(),
                                       maxpool.get(),   options.weights,
                                       options.maxpool_weights, &skeleton_fit};
  transfer::CheckOptions check_options;
  check_options.batch = options.batch;
  check_options.seed = options.seed;
  check_options.noise_sigmas.clear();
  for (const double cm : options.noise_cm)
    check_options.noise_sigmas.push_back(cm / 100.0);
  check_options.details->min_height = options.detail_cm[0] / 100.0;
  check_options.details->max_height = options.detail_cm[1] / 100.0;
  std::int64_t total = 0;
  for (const dataset::DatasetSplit& split : splits)
    total += split.reader.num_samples();
  Progress progress(output.err, !options.quiet && !options.json && stderr_is_terminal(), "triplets",
                    total);
  check_options.progress = [&](std::int64_t count) { progress.advance(count); };
  transfer::CheckReport report;
  report.dataset = options.data;
  report.protocol = protocol_of(plan);
  report.model = options.model.empty() ? "default body" : options.model;
  if (network) report.network = describe(options.weights, *network);
  if (maxpool) report.baselines.push_back(describe(options.maxpool_weights, *maxpool));
  report.details = check_options.details;
  report.methods = transfer::standard_methods(methods);
  for (const dataset::DatasetSplit& split : splits)
    report.splits.push_back(transfer::check_split(model, report.methods, split, check_options));
  progress.finish();
  std::vector<IdentityMeshView> viewed_identity_meshes;
  if (!mesh_files.empty())
    check_identity_meshes(options, methods, mesh_files, splits.front(), model, report,
                          viewed_identity_meshes);

  // 3. The report: files in --report, the Markdown (or JSON) on stdout.
  if (!options.report.empty()) {
    if (network && options.sheet_pairs > 0) {
      write_sheet(std::filesystem::path(options.report) / kSheetName, *network, splits,
                  report.splits, options.sheet_pairs, model);
      report.contact_sheet = kSheetName;
    }
    write_error_maps(options.report, model, report);
    report.viewer = write_viewer(options.report, model, splits, faces_of(splits.front()), report,
                                 viewed, viewed_identity_meshes);
    if (!report.viewer->missing.empty() && !options.quiet)
      output.err << "smplsynth: warning: " << report.viewer->missing << "\n";
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string markdown = transfer::check_markdown(report);
  const std::string json = transfer::check_json(report);
  if (!options.report.empty()) {
    io::write_file_atomically(std::filesystem::path(options.report) / kMarkdownName,
                              std::as_bytes(std::span(markdown)));
    io::write_file_atomically(std::filesystem::path(options.report) / kJsonName,
                              std::as_bytes(std::span(json)));
    const std::string page = transfer::check_html(report, learning_curve_of(options.weights));
    io::write_file_atomically(std::filesystem::path(options.report) / kPageName,
                              std::as_bytes(std::span(page)));
  }
  if (options.json)
    output.out << json;
  else if (!options.quiet)
    output.out << markdown;
  bool invariant = true;
  for (const transfer::SplitCheck& split : report.splits)
    invariant = invariant && (!split.order || split.order->passed);
  if (!invariant && !options.quiet)
    output.err << "smplsynth: warning: the network failed the vertex-order check (D.1)\n";
}

}  // namespace

void setup_check(CLI::App& app, Output& output) {
  auto options = std::make_shared<CheckCliOptions>();
  CLI::App* command = app.add_subcommand(
      "check",
      "Check pose-transfer methods end to end on a generated dataset: the seed's Table 4 with "
      "its baselines, PMD conventions, identities with details (D.3), error maps, and a "
      "network's vertex-order invariance and pose-noise robustness (docs/transfer.md)");
  command->add_option("--weights", options->weights,
                      "NPT weights to check: a PyTorch checkpoint (torch.save(state_dict)) or "
                      "smplsynth HDF5 weights (without: the baselines alone)");
  command->add_option("--variant", options->variant, "network variant of --weights")
      ->capture_default_str()
      ->check(one_of(transfer::kNptVariantNames));
  command->add_option("--maxpool-weights", options->maxpool_weights,
                      "weights of the max-pool variant (seed C.2), run as a baseline on the same "
                      "triplets");
  command
      ->add_option("--data", options->data,
                   "a dataset folder made by `smplsynth generate` (layout h5)")
      ->required();
  command->add_option("--model", options->model,
                      "the model the dataset was made with, for the skeleton baseline and D.3 "
                      "(default: the built-in body)");
  command->add_option("--identity-meshes", options->identity_meshes,
                      "D.3: a folder of identity meshes in the model's topology (e.g. FAUST "
                      "registrations), transferred without ground truth");
  command
      ->add_option("--split", options->splits,
                   "splits to check, comma-separated (default: every split but train)")
      ->delimiter(',');
  command->add_option("--report", options->report,
                      "folder that receives check.md, check.json, the error maps and the contact "
                      "sheets");
  command
      ->add_option("--view-triplets", options->view_triplets,
                   "triplets the report's 3D viewer shows beside each split's worst, median and "
                   "best: SPLIT:N (row N of the split), comma-separated")
      ->delimiter(',');
  command
      ->add_option("--noise-cm", options->noise_cm,
                   "D.2: standard deviations of the pose-mesh noise, in cm, comma-separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  command
      ->add_option("--detail-cm", options->detail_cm,
                   "D.3: the smallest and largest bump height, in cm (0,0: no detail)")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  command
      ->add_option("--sheet-pairs", options->sheet_pairs,
                   "best and worst pairs per split on the contact sheet (0: no sheet); pose "
                   "meshes per identity mesh")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  command->add_option("--batch", options->batch, "triplets per network call")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  command->add_option("--seed", options->seed, "seed of the check's shuffles, noise and details")
      ->capture_default_str();
  add_threads_option(*command, options->threads);
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->add_flag("--json", options->json, "print the report as JSON instead of Markdown");
  command->callback([options, &output] {
    if (options->detail_cm[0] > options->detail_cm[1])
      throw CLI::ValidationError("--detail-cm", "expected MIN,MAX with MIN ≤ MAX");
    run_check(*options, output);
  });
}

}  // namespace smplsynth::cli
