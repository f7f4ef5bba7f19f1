#include "check_viewer.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <span>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/io/base64.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/gltf_file.hpp"
#include "smplsynth/render/error_map.hpp"
#include "smplsynth/transfer/metrics.hpp"
#include "viewer_files.hpp"

namespace smplsynth::cli {
namespace {

// The installed scripts the page runs and the README that names their version and licence
// (CMakeLists.txt copies them into share/smplsynth/viewer).
constexpr std::array<const char*, 5> kViewerFiles{"three.min.js", "GLTFLoader.js",
                                                  "OrbitControls.js", "viewer.js", "README"};
constexpr const char* kViewerFolder = "viewer";
constexpr const char* kMeshFolder = "viewer/meshes";

// The colours of the contact sheet (render/transfer_sheet.hpp): identity blue, pose mesh green,
// ground truth grey; the prediction carries its error's colours.
constexpr const char* kIdentityColour = "#739ee6";
constexpr const char* kPoseColour = "#73cc80";
constexpr const char* kTargetColour = "#b3b3b3";
constexpr const char* kNetworkColour = "#f2a64d";
constexpr const char* kSkeletonColour = "#b38cd9";

// A mesh of the viewer as a static glTF binary file, vertex colours when given. Without normals:
// viewer.js computes them, and the page loads a third less.
//   vertices  V×3, metres;  colours  V×3 RGB, or 0 rows
void write_glb(const std::filesystem::path& path, const std::string& name,
               const RowMatrixXf& vertices, const FaceMatrix& faces,
               const RowMatrixX<std::uint8_t>& colours) {
  io::GltfSkinnedMesh mesh;
  mesh.name = name;
  mesh.positions = vertices;
  mesh.faces = faces;
  mesh.colours = colours;
  io::write_gltf(path, mesh);
}

// An entry's meshes, written as .glb files and, in one script, as the same bytes in base64.
class EntryWriter {
 public:
  EntryWriter(const std::filesystem::path& dir, std::string stem, std::string label)
      : dir_(dir), stem_(std::move(stem)) {
    entry_.label = std::move(label);
    entry_.script = std::string(kMeshFolder) + "/" + stem_ + ".js";
  }

  // Writes mesh `key` and adds its panel.
  void add(transfer::ViewerPanel panel, const RowMatrixXf& vertices, const FaceMatrix& faces,
           const RowMatrixX<std::uint8_t>& colours = {}) {
    const std::string file = std::string(kMeshFolder) + "/" + stem_ + "-" + panel.mesh + ".glb";
    write_glb(dir_ / file, stem_ + "-" + panel.mesh, vertices, faces, colours);
    meshes_[panel.mesh] = io::base64(io::read_file_bytes(dir_ / file));
    entry_.files.push_back(file);
    entry_.panels.push_back(std::move(panel));
  }

  void set_legend(std::string title, double low, double high) {
    entry_.legend = std::move(title);
    entry_.legend_low = low;
    entry_.legend_high = high;
  }

  // Writes the script, which hands the meshes to viewer.js (before or after it has run):
  // (window.smplsynthMeshes = window.smplsynthMeshes || []).push({script, meshes: {KEY: BASE64}}).
  transfer::ViewerEntry finish() {
    write_data_script(dir_ / entry_.script, "smplsynthMeshes",
                      {{"script", entry_.script}, {"meshes", meshes_}});
    return std::move(entry_);
  }

 private:
  std::filesystem::path dir_;
  std::string stem_;
  transfer::ViewerEntry entry_;
  nlohmann::ordered_json meshes_ = nlohmann::ordered_json::object();
};

// A triplet to show and why: "worst", "median", "best", "named" (several when they coincide).
struct ChosenTriplet {
  std::int64_t sample = 0;
  std::string why;
};

void choose(std::vector<ChosenTriplet>& chosen, std::int64_t sample, const std::string& why) {
  for (ChosenTriplet& c : chosen)
    if (c.sample == sample) {
      if (c.why.find(why) == std::string::npos) c.why += ", " + why;
      return;
    }
  chosen.push_back({sample, why});
}

// The worst, median and best triplets of one split by per-triplet PMD (N values, sample order),
// then the named ones.
std::vector<ChosenTriplet> chosen_triplets(const std::vector<double>& pmd,
                                           const std::string& split,
                                           const std::vector<ViewedTriplet>& viewed) {
  std::vector<std::int64_t> order(pmd.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int64_t a, std::int64_t b) { return pmd[a] < pmd[b]; });
  std::vector<ChosenTriplet> chosen;
  if (order.empty()) return chosen;
  choose(chosen, order.back(), "worst");
  choose(chosen, order[(order.size() - 1) / 2], "median");
  choose(chosen, order.front(), "best");
  for (const ViewedTriplet& v : viewed)
    if (v.split == split) choose(chosen, v.sample, "named");
  return chosen;
}

// The red end of a triplet's colour ramp, metres: its 95th percentile of vertex error rounded up
// to 1, 2 or 5 × 10ⁿ mm, so that the body is not one colour whatever the error's size (the worst
// triplets of a weak network err by 8 cm on average) and the colour bar reads in round numbers.
//   errors  V per-vertex distances, metres
double ramp_top(Eigen::VectorXd errors) {
  const auto rank = static_cast<Eigen::Index>(0.95 * double(errors.size() - 1));
  std::nth_element(errors.data(), errors.data() + rank, errors.data() + errors.size());
  const double mm = std::max(errors(rank) * 1e3, 1e-3);
  const double decade = std::pow(10.0, std::floor(std::log10(mm)));
  for (const double step : {1.0, 2.0, 5.0})
    if (step * decade >= mm * (1 - 1e-9)) return step * decade * 1e-3;
  return 10 * decade * 1e-3;
}

// One triplet's entry: its four meshes (model vertex order), the prediction coloured by its error.
transfer::ViewerEntry triplet_entry(const std::filesystem::path& dir,
                                    const transfer::CheckedMethod& method,
                                    const dataset::DatasetSplit& split, const ChosenTriplet& chosen,
                                    double pmd, const FaceMatrix& faces) {
  const transfer::TripletMeshes m = transfer::transfer_triplet(method.predict, split, chosen.sample);
  const Eigen::VectorXd errors = transfer::vertex_errors(m.prediction, m.target);
  const render::ErrorRamp ramp{0.0, ramp_top(errors)};
  char score[64];
  std::snprintf(score, sizeof score, "PMD ×10⁴ %.2f, mean error %.1f mm", pmd * 1e4,
                errors.mean() * 1e3);
  EntryWriter entry(dir, split.name + "-" + std::to_string(chosen.sample),
                    split.name + ": " + chosen.why + ", sample " + std::to_string(chosen.sample) +
                        " (" + score + ")");
  entry.add({"identity", "identity", kIdentityColour, ""}, m.identity, faces);
  entry.add({"pose mesh", "pose", kPoseColour, ""}, m.pose, faces);
  entry.add({"prediction", "prediction", "", "target"}, m.prediction, faces,
            render::vertex_error_colours(errors, ramp));
  entry.add({"ground truth", "target", kTargetColour, ""}, m.target, faces);
  entry.set_legend("distance to the ground truth", ramp.low, ramp.high);
  return entry.finish();
}

// The splits' error maps side by side on the model's rest mesh, on the report's one ramp.
transfer::ViewerEntry error_map_entry(const std::filesystem::path& dir, const body::Model& model,
                                      const transfer::CheckReport& report) {
  const body::ModelArrays& a = model.arrays();
  const render::ErrorRamp ramp{report.error_map_low, report.error_map_high};
  std::string method = transfer::subject_of(report.methods).label;
  std::erase(method, '`');  // Markdown's code marks; the selector shows plain text
  EntryWriter entry(dir, "error_maps", "mean error per vertex of " + method + ", every split");
  for (const transfer::SplitCheck& split : report.splits)
    entry.add({split.split + ": mean over " + std::to_string(split.triplets) + " triplets",
               "error_map_" + split.split, "", ""},
              a.v_template, a.faces, render::vertex_error_colours(split.error_map.mean_error, ramp));
  entry.set_legend("mean distance to the ground truth", ramp.low, ramp.high);
  return entry.finish();
}

// A user's identity mesh onto a pose mesh: no ground truth, so no error colours.
transfer::ViewerEntry identity_mesh_entry(const std::filesystem::path& dir,
                                          const IdentityMeshView& view, std::size_t index,
                                          const FaceMatrix& faces) {
  EntryWriter entry(dir, "identity_mesh-" + std::to_string(index),
                    "D.3 identity mesh " + view.mesh + " onto the pose mesh of " + view.split +
                        " sample " + std::to_string(view.sample) + " (no ground truth)");
  entry.add({"identity: " + view.mesh, "identity", kIdentityColour, ""}, view.identity, faces);
  entry.add({"pose mesh", "pose", kPoseColour, ""}, view.pose, faces);
  if (view.network) entry.add({"network", "network", kNetworkColour, ""}, *view.network, faces);
  entry.add({"skeleton oracle", "skeleton", kSkeletonColour, ""}, view.skeleton, faces);
  return entry.finish();
}

}  // namespace

ViewedTriplet parse_viewed_triplet(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  ViewedTriplet viewed;
  if (colon != std::string::npos && colon > 0) {
    viewed.split = text.substr(0, colon);
    const char* first = text.data() + colon + 1;
    const char* last = text.data() + text.size();
    const auto [end, error] = std::from_chars(first, last, viewed.sample);
    if (error == std::errc() && end == last && first != last && viewed.sample >= 0) return viewed;
  }
  throw CLI::ValidationError("--view-triplets",
                             "'" + text + "': expected SPLIT:N, a split and a triplet's row in it");
}

void check_viewed_triplets(const std::vector<ViewedTriplet>& viewed,
                           const std::vector<dataset::DatasetSplit>& splits) {
  std::vector<std::string> names;
  for (const dataset::DatasetSplit& split : splits)
    names.push_back(split.name);
  for (const ViewedTriplet& v : viewed) {
    const auto found = std::find(names.begin(), names.end(), v.split);
    if (found == names.end())
      fail("--view-triplets", unknown_name("split", v.split, names) + " (the checked splits)");
    const std::int64_t N = splits[found - names.begin()].reader.num_samples();
    if (v.sample >= N)
      fail("--view-triplets", v.split + ":" + std::to_string(v.sample) + ": the split has " +
                                  std::to_string(N) + " triplets, rows 0 to " +
                                  std::to_string(N - 1));
  }
}

transfer::ReportViewer write_viewer(const std::filesystem::path& dir, const body::Model& model,
                                    const std::vector<dataset::DatasetSplit>& splits,
                                    const FaceMatrix& faces, const transfer::CheckReport& report,
                                    const std::vector<ViewedTriplet>& viewed,
                                    const std::vector<IdentityMeshView>& identity_meshes) {
  transfer::ReportViewer viewer;
  const std::filesystem::path scripts = installed_viewer();
  if (scripts.empty()) {
    viewer.missing =
        "three.js (Debian's libjs-three) was not installed when smplsynth was built (no "
        "share/smplsynth/viewer), so this report has no 3D viewer";
    return viewer;
  }
  std::filesystem::create_directories(dir / kMeshFolder);
  copy_viewer_scripts(scripts, dir / kViewerFolder, kViewerFiles);
  const transfer::CheckedMethod& subject = transfer::subject_of(report.methods);
  for (std::size_t s = 0; s < splits.size(); ++s) {
    const std::vector<double>& pmd = report.splits[s].method(subject.key).pmd.per_triplet;
    for (const ChosenTriplet& chosen : chosen_triplets(pmd, splits[s].name, viewed))
      viewer.entries.push_back(
          triplet_entry(dir, subject, splits[s], chosen, pmd[chosen.sample], faces));
  }
  if (report.error_map_low < report.error_map_high)
    viewer.entries.push_back(error_map_entry(dir, model, report));
  for (std::size_t m = 0; m < identity_meshes.size(); ++m)
    viewer.entries.push_back(identity_mesh_entry(dir, identity_meshes[m], m, faces));
  return viewer;
}

}  // namespace smplsynth::cli
