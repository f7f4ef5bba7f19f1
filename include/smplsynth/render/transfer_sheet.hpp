// A contact sheet of pose-transfer results: one row per triplet, four pictures per row —
// identity, pose mesh, prediction, ground truth — seen from the front, or another view (what
// `smplsynth check` draws for its best and worst pairs: an animal from its side), under a header that names the columns and tells the
// prediction's colours in millimetres.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "smplsynth/render/camera.hpp"
#include "smplsynth/render/text.hpp"

namespace smplsynth::render {

// One triplet's meshes, V×3 each, metres, sharing the sheet's faces (model vertex order).
struct TransferSheetRow {
  RowMatrixXf identity, pose, prediction, target;
  std::string label;  // UTF-8, one line over the row (e.g. split, rank, PMD); none when empty
};

struct TransferSheetOptions {
  int cell_width = 160;  // pixels per picture
  int cell_height = 256;
  double error_scale = 0.05;              // metres: prediction error shown fully red (0 is white)
  View view = View::kFront;               // in the body's terms (camera.hpp)
  body::BodyAxes axes = body::kSmplAxes;  // the meshes' model's (world_from_body)
};

// The columns' titles, left to right.
inline const std::array<std::string, 4> kTransferSheetTitles{"identity", "pose mesh", "prediction",
                                                             "ground truth"};
// Pixels of the line over a row that has a label.
inline constexpr int kRowLabelHeight = kTextHeight + 2;

// Writes the sheet as an RGB PNG (atomically, png.hpp), W = 4·cell_width wide. At the top a
// header band (legend_band, error_map.hpp: kLegendBandHeight pixels) with the columns' titles
// (kTransferSheetTitles) and, under "prediction", the legend of its colours: 0 to error_scale in
// mm. Then the rows top to bottom in the given order, each cell_height high, under its label's
// line (kRowLabelHeight) when it has one. Steps per row: 1. centre every mesh on its bounding
// box; 2. one camera of options.view (draw_mesh_sheet) framing all four, so that sizes compare
// within the row (an animal is drawn from its side);
// 3. draw each mesh in its cell: identity blue, pose mesh green, ground truth grey, and the
// prediction coloured per face by the mean distance of its corners to the ground truth's (both
// centred), white at 0 through red at error_scale and above. Cells, rows and the header are
// separated by 1-pixel grey lines. Throws Error for no rows, meshes whose shapes differ, faces out
// of range, a bad size (a sheet taller than kMaxImageSide included), error_scale ≤ 0, or a label
// that is not UTF-8.
void write_transfer_sheet(const std::filesystem::path& path,
                          const std::vector<TransferSheetRow>& rows, const FaceMatrix& faces,
                          const TransferSheetOptions& options = {});

}  // namespace smplsynth::render
