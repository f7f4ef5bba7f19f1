#include "smplsynth/render/transfer_sheet.hpp"

#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/render/error_map.hpp"
#include "smplsynth/render/mesh_sheet.hpp"
#include "smplsynth/render/png.hpp"
#include "smplsynth/render/rasterizer.hpp"

namespace smplsynth::render {
namespace {

const Eigen::Vector3f kIdentityColour(0.45f, 0.62f, 0.90f);
const Eigen::Vector3f kPoseColour(0.45f, 0.80f, 0.50f);
const Eigen::Vector3f kTargetColour(0.72f, 0.72f, 0.72f);

// F colours: the mean of the corners' distances (both meshes centred) on the error ramp.
std::vector<Eigen::Vector3f> error_colours(const RowMatrixXf& prediction, const RowMatrixXf& target,
                                           const FaceMatrix& faces, double scale) {
  const Eigen::VectorXd distance =
      (centred_on_box(prediction) - centred_on_box(target)).rowwise().norm().cast<double>();
  return face_error_colours(distance, faces, {0.0, scale});
}

void require_rows(const std::filesystem::path& path, const std::vector<TransferSheetRow>& rows,
                  const FaceMatrix& faces, const TransferSheetOptions& options) {
  if (rows.empty()) fail(path.string(), "a contact sheet needs at least one row");
  if (!(options.error_scale > 0))
    fail(path.string(),
         "error_scale: expected a positive length, got " + std::to_string(options.error_scale));
  long height = kLegendBandHeight;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const TransferSheetRow& row = rows[r];
    for (const RowMatrixXf* mesh : {&row.pose, &row.prediction, &row.target})
      if (row.identity.rows() != rows.front().identity.rows() ||
          mesh->rows() != row.identity.rows() || mesh->cols() != 3)
        fail(path.string(), "row " + std::to_string(r) + ": expected four V×3 meshes with V = " +
                                std::to_string(row.identity.rows()));
    if (faces.rows() == 0 || faces.minCoeff() < 0 || faces.maxCoeff() >= row.identity.rows())
      fail(path.string(),
           "faces: expected indices in [0, " + std::to_string(row.identity.rows()) + ")");
    height += options.cell_height + (row.label.empty() ? 0 : kRowLabelHeight);
  }
  if (height > kMaxImageSide)
    fail(path.string(), std::to_string(rows.size()) + " rows of " +
                            std::to_string(options.cell_height) +
                            " pixels: expected a sheet of at most " +
                            std::to_string(kMaxImageSide) + " pixels a side");
}

// The header: the columns' titles, and the prediction's legend under its title.
RgbImage header(int cell_width, double error_scale) {
  const int prediction = 2 * cell_width;  // the prediction column's left edge
  RgbImage band = legend_band(4 * cell_width, prediction + kBandMargin,
                              cell_width - 2 * kBandMargin, {0.0, error_scale});
  for (int c = 0; c < 4; ++c)
    draw_text(band, c * cell_width + kBandMargin, kBandTitleTop, kTransferSheetTitles[c]);
  return band;
}

// One row's four pictures (draw_mesh_sheet).
RgbImage row_picture(const std::filesystem::path& path, const TransferSheetRow& row,
                     const FaceMatrix& faces, const TransferSheetOptions& options) {
  const std::vector<std::vector<SheetCell>> cells{
      {{row.identity, {kIdentityColour}, options.view},
       {row.pose, {kPoseColour}, options.view},
       {row.prediction, error_colours(row.prediction, row.target, faces, options.error_scale),
        options.view},
       {row.target, {kTargetColour}, options.view}}};
  return draw_mesh_sheet(path, cells, faces,
                         {options.cell_width, options.cell_height, options.axes});
}

// The line of a row's label, W pixels wide.
RgbImage label_line(int width, const std::string& label) {
  RgbImage line = blank_image(width, kRowLabelHeight);
  draw_text(line, kBandMargin, 1, label);
  return line;
}

}  // namespace

void write_transfer_sheet(const std::filesystem::path& path,
                          const std::vector<TransferSheetRow>& rows, const FaceMatrix& faces,
                          const TransferSheetOptions& options) {
  require_rows(path, rows, faces, options);
  // The rows first: drawing them checks the cell size that the header is drawn with.
  std::vector<RgbImage> pictures(1);
  for (const TransferSheetRow& row : rows) {
    const std::size_t top = pictures.size();
    pictures.push_back(row_picture(path, row, faces, options));
    if (!row.label.empty())
      pictures.insert(pictures.begin() + top, label_line(pictures.back().width, row.label));
    fill_box(pictures[top], 0, 0, pictures[top].width, 1, kSeparatorColour);  // parts the rows
  }
  pictures.front() = header(options.cell_width, options.error_scale);
  const RgbImage sheet = stacked(pictures);
  write_png(path, sheet.width, sheet.height, sheet.rgb);
}

}  // namespace smplsynth::render
