// A contact sheet of pose-transfer results: one row per triplet, four pictures per row —
// identity, pose mesh, prediction, ground truth — seen from the front, or another view (what
// `smplsynth check` draws for its best and worst pairs: an animal from its side).
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "smplsynth/render/camera.hpp"

namespace smplsynth::render {

// One triplet's meshes, V×3 each, metres, sharing the sheet's faces (model vertex order).
struct TransferSheetRow {
  RowMatrixXf identity, pose, prediction, target;
};

struct TransferSheetOptions {
  int cell_width = 160;  // pixels per picture
  int cell_height = 256;
  double error_scale = 0.05;              // metres: prediction error shown fully red (0 is white)
  View view = View::kFront;               // in the body's terms (camera.hpp)
  body::BodyAxes axes = body::kSmplAxes;  // the meshes' model's (world_from_body)
};

// Writes the sheet as an RGB PNG (atomically, png.hpp): rows top to bottom in the given order,
// each W = 4·cell_width wide. Steps per row: 1. centre every mesh on its bounding box; 2. one
// camera of options.view (write_mesh_sheet) framing all four, so that sizes compare within the
// row; 3. draw each mesh in its cell: identity blue, pose mesh green, ground truth grey, and the
// prediction coloured per face by the mean distance of its corners to the ground truth's (both
// centred), white at 0 through red at error_scale and above. Cells are separated by 1-pixel grey
// lines.
// Throws Error for no rows, meshes whose shapes differ, faces out of range, or a bad size.
void write_transfer_sheet(const std::filesystem::path& path,
                          const std::vector<TransferSheetRow>& rows, const FaceMatrix& faces,
                          const TransferSheetOptions& options = {});

}  // namespace smplsynth::render
