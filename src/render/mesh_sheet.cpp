#include "smplsynth/render/mesh_sheet.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/render/png.hpp"
#include "smplsynth/render/rasterizer.hpp"
#include "smplsynth/render/shade.hpp"

namespace smplsynth::render {
namespace {

// Copies a cell's H×W×3 picture into the sheet at (column, row) of cells.
void place(RgbImage& sheet, const std::vector<std::uint8_t>& cell, int cell_width, int cell_height,
           int column, int row) {
  for (int y = 0; y < cell_height; ++y) {
    const auto from = cell.begin() + 3 * y * cell_width;
    const auto to =
        sheet.rgb.begin() + 3 * ((row * cell_height + y) * sheet.width + column * cell_width);
    std::copy(from, from + 3 * cell_width, to);
  }
}

void draw_separators(RgbImage& sheet, int cell_width, int cell_height) {
  for (int x = cell_width; x < sheet.width; x += cell_width)
    fill_box(sheet, x, 0, 1, sheet.height, kSeparatorColour);
  for (int y = cell_height; y < sheet.height; y += cell_height)
    fill_box(sheet, 0, y, sheet.width, 1, kSeparatorColour);
}

void require_cells(const std::filesystem::path& path,
                   const std::vector<std::vector<SheetCell>>& rows, const FaceMatrix& faces,
                   const SheetOptions& options, std::size_t columns) {
  const int cw = options.cell_width, ch = options.cell_height;
  if (rows.empty() || columns == 0) fail(path.string(), "a sheet needs at least one picture");
  if (cw < 8 || ch < 8 || cw * static_cast<long>(columns) > kMaxImageSide ||
      ch * static_cast<long>(rows.size()) > kMaxImageSide)
    fail(path.string(), "cell size " + std::to_string(cw) + "x" + std::to_string(ch) + " for " +
                            std::to_string(rows.size()) + "×" + std::to_string(columns) +
                            " cells: expected cells of at least 8x8 in a sheet of at most " +
                            std::to_string(kMaxImageSide) + " pixels a side");
  const Eigen::Index V = rows.front().empty() ? 0 : rows.front().front().vertices.rows();
  if (faces.rows() == 0 || faces.minCoeff() < 0 || faces.maxCoeff() >= V)
    fail(path.string(), "faces: expected indices in [0, " + std::to_string(V) + ")");
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (const SheetCell& cell : rows[r]) {
      if (cell.vertices.rows() != V || cell.vertices.cols() != 3)
        fail(path.string(),
             "row " + std::to_string(r) + ": expected V×3 meshes with V = " + std::to_string(V));
      if (cell.colours.size() != 1 && cell.colours.size() != static_cast<std::size_t>(faces.rows()))
        fail(path.string(), "row " + std::to_string(r) + ": expected 1 or " +
                                std::to_string(faces.rows()) + " face colours, got " +
                                std::to_string(cell.colours.size()));
    }
}

}  // namespace

RowMatrixXf centred_on_box(const RowMatrixXf& mesh) {
  const Eigen::RowVector3f centre = (mesh.colwise().minCoeff() + mesh.colwise().maxCoeff()) / 2;
  return mesh.rowwise() - centre;
}

RgbImage draw_mesh_sheet(const std::filesystem::path& path,
                         const std::vector<std::vector<SheetCell>>& rows, const FaceMatrix& faces,
                         const SheetOptions& options) {
  std::size_t columns = 0;
  for (const std::vector<SheetCell>& row : rows)
    columns = std::max(columns, row.size());
  require_cells(path, rows, faces, options, columns);
  const int cw = options.cell_width, ch = options.cell_height;
  const int width = cw * static_cast<int>(columns), height = ch * static_cast<int>(rows.size());
  RgbImage sheet = blank_image(width, height);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    // 1. Centred meshes; 2. one camera per view, framing the row's meshes.
    std::vector<RowMatrixXf> meshes;
    std::map<View, RowMatrixXf> seen;
    for (const SheetCell& cell : rows[r]) {
      meshes.push_back(centred_on_box(cell.vertices));
      RowMatrixXf& all = seen[cell.view];
      all.conservativeResize(all.rows() + meshes.back().rows(), 3);
      all.bottomRows(meshes.back().rows()) = meshes.back();
    }
    std::map<View, Camera> cameras;
    for (const auto& [view, all] : seen)
      cameras.emplace(view,
                      fit_camera(view_rotation(view) * world_from_body(options.axes), all, cw, ch));
    // 3. The cells.
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const SheetCell& cell = rows[r][c];
      Frame frame(cw, ch);
      rasterize(cameras.at(cell.view), meshes[c], faces, frame);
      const std::vector<std::uint8_t> picture =
          cell.colours.size() == 1 ? shade(frame, [&](int, int) { return cell.colours.front(); })
                                   : shade(frame, std::span<const Eigen::Vector3f>(cell.colours));
      place(sheet, picture, cw, ch, static_cast<int>(c), static_cast<int>(r));
    }
  }
  draw_separators(sheet, cw, ch);
  return sheet;
}

void write_mesh_sheet(const std::filesystem::path& path,
                      const std::vector<std::vector<SheetCell>>& rows, const FaceMatrix& faces,
                      const SheetOptions& options) {
  const RgbImage sheet = draw_mesh_sheet(path, rows, faces, options);
  write_png(path, sheet.width, sheet.height, sheet.rgb);
}

}  // namespace smplsynth::render
