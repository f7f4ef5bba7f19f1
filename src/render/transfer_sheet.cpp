#include "smplsynth/render/transfer_sheet.hpp"

#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/render/error_map.hpp"
#include "smplsynth/render/mesh_sheet.hpp"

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

}  // namespace

void write_transfer_sheet(const std::filesystem::path& path,
                          const std::vector<TransferSheetRow>& rows, const FaceMatrix& faces,
                          const TransferSheetOptions& options) {
  if (rows.empty()) fail(path.string(), "a contact sheet needs at least one row");
  std::vector<std::vector<SheetCell>> cells;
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
    cells.push_back(
        {{row.identity, {kIdentityColour}, options.view},
         {row.pose, {kPoseColour}, options.view},
         {row.prediction, error_colours(row.prediction, row.target, faces, options.error_scale),
          options.view},
         {row.target, {kTargetColour}, options.view}});
  }
  write_mesh_sheet(path, cells, faces, {options.cell_width, options.cell_height, options.axes});
}

}  // namespace smplsynth::render
