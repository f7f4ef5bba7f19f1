// The report of `smplsynth check`: a Markdown page laid out like the seed's Table 4, and the same
// numbers as JSON (docs/transfer.md describes both).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "smplsynth/transfer/check.hpp"

namespace smplsynth::transfer {

// What was checked, as the report names it.
struct CheckedNetwork {
  std::string weights;                         // as the user named the file
  std::string weights_sha256;                  // of the file
  NptVariant variant = NptVariant::kOriginal;  // named by kNptVariantNames
  std::string widths;                          // NptWidths::to_string()
};

// One user identity mesh transferred onto one pose mesh (no ground truth).
struct IdentityMeshRow {
  std::string mesh;                         // the file, as found in --identity-meshes
  std::string split;                        // where the pose mesh comes from
  std::int64_t sample = 0;                  // its triplet in the split
  std::array<std::int32_t, 2> pose_mesh{};  // (identity id, pose id) of the pose mesh
  double skeleton_moved = 0.0;  // metres: mean vertex error of the skeleton's output against
                                // the identity itself (how far the transfer moved it)
  std::optional<double> network_vs_skeleton;  // metres: mean vertex error between the two outputs
};

// The paper whose splits the dataset has (dataset/protocol.hpp), for the labels of every table.
struct CheckedProtocol {
  std::string name;               // "3d-corenet"; empty when the dataset has no protocol
  std::string paper;              // "3D-CoreNet (Song et al., NeurIPS 2021)"
  bool scale_normalised = false;  // its PMD is the scale-normalised one, not NPT's
};

// One view of the web page's 3D viewer: a mesh of its entry drawn in a view of its own, all views
// sharing one camera.
struct ViewerPanel {
  std::string title;    // above the view: "identity", "pose mesh", "prediction", ...
  std::string mesh;     // the mesh's key in its entry's script
  std::string colour;   // "#rrggbb", or empty to draw the file's vertex colours
  std::string overlay;  // the key of a mesh of the entry that the page can draw over this one
                        // (the ground truth over the prediction), or empty
};

// What the viewer's selector offers: a triplet's four meshes, or the splits' error maps.
struct ViewerEntry {
  std::string label;   // the selector's text
  std::string script;  // relative to the report: the entry's meshes (base64 glTF binary) in a
                       // script, which a page opened from the file system may load
  std::vector<std::string> files;  // the same meshes as .glb files, relative to the report
  std::vector<ViewerPanel> panels;
  std::string legend;         // the colour bar's title, or empty for no colour bar
  double legend_low = 0.0;    // metres: the value drawn white
  double legend_high = 0.0;   // metres: the value drawn red (and every larger one)
};

// The page's 3D viewer: the scripts it runs (three.js and the page's own, in viewer/) and its
// entries; or, when those scripts were not installed, why the page has none.
struct ReportViewer {
  std::vector<ViewerEntry> entries;
  std::string missing;  // the page's one line instead of the viewer, or empty
};

struct CheckReport {
  std::string dataset;                    // the dataset folder, as given
  CheckedProtocol protocol;
  std::string model;                      // the model the skeleton method and D.3 used
  std::optional<CheckedNetwork> network;  // the checked network, when given
  std::vector<CheckedNetwork> baselines;  // 0 or 1: the network of the kBaselineMethod row
  std::vector<CheckedMethod> methods;     // the table the splits were checked with
  std::optional<DetailRange> details;     // D.3's bump sizes, when it ran
  std::vector<SplitCheck> splits;         // each with its error map's files when drawn
  double error_map_low = 0.0;             // metres: the error drawn white (the maps' smallest)
  double error_map_high = 0.0;            // metres: the error drawn red (the maps' largest)
  std::vector<IdentityMeshRow> identity_meshes;
  std::string identity_sheet;  // file name of their contact sheet, or empty
  std::int64_t identity_sheet_meshes = 0;  // the first meshes whose rows the sheet shows
  std::string contact_sheet;   // file name of the picture beside the report, or empty
  std::optional<ReportViewer> viewer;  // the web page's 3D viewer, when drawn
  double seconds = 0.0;        // wall time of the whole check
};

// Markdown (PMD printed ×10⁴, in m² as the papers do): the Table 4 comparison, the three PMD
// conventions, then per split the distribution, the worst pairs, D.3, the error maps and the
// D.1 / D.2 robustness tables, and the identity meshes.
std::string check_markdown(const CheckReport& report);

// The same content as one JSON object, PMD in m² (unscaled); keys in docs/transfer.md.
std::string check_json(const CheckReport& report);

// A training run's learning curve: its evaluations as tools/npt/train.py writes them (eval.csv,
// or curve.csv for several stages: step, seconds, one pmd_<split>_x1e4 column per split).
struct LearningCurve {
  std::string file;                      // as found
  std::vector<std::string> splits;       // S evaluated splits
  std::vector<std::int64_t> steps;       // N training steps
  std::vector<std::vector<double>> pmd;  // S×N: PMD, m²
};

// The report as one web page (`check --report`'s index.html): check_markdown's text as HTML,
// then per split a histogram of the checked method's per-triplet PMD and, when given, the
// learning curve, both inline SVG, and the 3D viewer when the report has one. It fetches nothing
// from elsewhere: the pictures it shows and the viewer's scripts are the files beside it, and
// without a viewer it runs no script.
std::string check_html(const CheckReport& report, const std::optional<LearningCurve>& curve);

}  // namespace smplsynth::transfer
