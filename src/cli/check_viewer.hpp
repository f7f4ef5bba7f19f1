// The 3D viewer of `smplsynth check --report`'s web page (docs/transfer.md, "The 3D viewer"): the
// meshes it shows, written beside the page as glTF binary files and as scripts of the same bytes,
// and the scripts it runs (three.js and viewer.js), copied from share/smplsynth/viewer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/transfer/check_report.hpp"

namespace smplsynth::cli {

// A triplet named by --view-triplets: row `sample` of split `split`.
struct ViewedTriplet {
  std::string split;
  std::int64_t sample = 0;
};

// A mesh of --identity-meshes transferred onto a pose mesh (D.3, no ground truth): V×3 each,
// metres, model vertex order.
struct IdentityMeshView {
  std::string mesh;  // the file's name
  std::string split;
  std::int64_t sample = 0;  // the pose mesh's triplet
  RowMatrixXf identity, pose, skeleton;
  std::optional<RowMatrixXf> network;
};

// "SPLIT:N" → {SPLIT, N}; a usage error (CLI::ValidationError) for any other text.
ViewedTriplet parse_viewed_triplet(const std::string& text);

// Error naming --view-triplets for a split that is not among those checked or a row outside it.
void check_viewed_triplets(const std::vector<ViewedTriplet>& viewed,
                           const std::vector<dataset::DatasetSplit>& splits);

// Writes DIR/viewer/ — the viewer's scripts and README, and in meshes/ the entries' files — and
// returns the entries for the page: per split, the worst, median and best triplets by the
// checked method's PMD, then `viewed`, each as identity, pose mesh, prediction (coloured by each
// vertex's distance to the ground truth, both centred on their bounding boxes, white at 0 to red
// at the triplet's 95th percentile rounded up to 1, 2 or 5 × 10ⁿ mm) and ground truth; then the
// splits' error maps on the model's
// rest mesh (the report's ramp); then each of `identity_meshes` with the network's and the
// skeleton method's outputs. When the scripts are not installed, writes nothing and returns
// a viewer whose `missing` says so.
//   model   the model the dataset was made with (its rest mesh carries the error maps)
//   splits  the checked splits, in the order of report.splits
//   faces   F×3, the dataset's faces in model vertex order
transfer::ReportViewer write_viewer(const std::filesystem::path& dir, const body::Model& model,
                                    const std::vector<dataset::DatasetSplit>& splits,
                                    const FaceMatrix& faces, const transfer::CheckReport& report,
                                    const std::vector<ViewedTriplet>& viewed,
                                    const std::vector<IdentityMeshView>& identity_meshes);

}  // namespace smplsynth::cli
