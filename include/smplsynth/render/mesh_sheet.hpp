// A sheet of mesh pictures in rows of cells, each cell one mesh in flat face colours seen from a
// named view: what the transfer contact sheet, the error maps and the identity-mesh sheet of
// `smplsynth check` are drawn with.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "smplsynth/render/camera.hpp"
#include "smplsynth/render/image.hpp"

namespace smplsynth::render {

// The mesh moved so that its bounding box is centred on the origin (how every cell is drawn).
//   mesh  V×3, metres → V×3
RowMatrixXf centred_on_box(const RowMatrixXf& mesh);

struct SheetCell {
  RowMatrixXf vertices;                  // V×3, metres, sharing the sheet's faces
  std::vector<Eigen::Vector3f> colours;  // F face colours, or 1 for every face; RGB in [0, 1]
  View view = View::kFront;
};

struct SheetOptions {
  int cell_width = 160;  // pixels per picture
  int cell_height = 256;
  // The meshes' model's axes (world_from_body), so that each view is the body's.
  body::BodyAxes axes = body::kSmplAxes;
};

// Draws the sheet: rows top to bottom, W = (the longest row's cells) · cell_width. Steps per
// row: 1. centre every mesh on its bounding box; 2. per view, one camera (fit_camera, the view turned by
// world_from_body(options.axes), so that a z-up animal stands) framing all the row's meshes seen
// from it, so that sizes compare within the row; 3. each cell rasterised
// and shaded (shade.hpp). Cells are separated by 1-pixel grey lines; a short row leaves its last
// cells white. Throws Error, naming `path` (the file the sheet is for), for no rows, a cell whose
// mesh is not V×3 with V = the first cell's, faces out of range, colours of another count than 1
// or F, or a sheet larger than kMaxImageSide.
RgbImage draw_mesh_sheet(const std::filesystem::path& path,
                         const std::vector<std::vector<SheetCell>>& rows, const FaceMatrix& faces,
                         const SheetOptions& options = {});

// Writes draw_mesh_sheet's picture at `path` as an RGB PNG (atomically, png.hpp).
void write_mesh_sheet(const std::filesystem::path& path,
                      const std::vector<std::vector<SheetCell>>& rows, const FaceMatrix& faces,
                      const SheetOptions& options = {});

// The colour of the lines that separate a sheet's cells: light grey.
inline const Eigen::Vector3f kSeparatorColour = Eigen::Vector3f::Constant(200.0f / 255.0f);

}  // namespace smplsynth::render
