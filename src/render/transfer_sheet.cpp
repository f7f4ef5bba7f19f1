#include "smplsynth/render/transfer_sheet.hpp"

#include <algorithm>
#include <cstdint>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/render/png.hpp"
#include "smplsynth/render/rasterizer.hpp"
#include "smplsynth/render/shade.hpp"

namespace smplsynth::render {
namespace {

const Eigen::Vector3f kIdentityColour(0.45f, 0.62f, 0.90f);
const Eigen::Vector3f kPoseColour(0.45f, 0.80f, 0.50f);
const Eigen::Vector3f kTargetColour(0.72f, 0.72f, 0.72f);
constexpr std::uint8_t kSeparator = 200;

RowMatrixXf centred(const RowMatrixXf& mesh) {
  const Eigen::RowVector3f centre = (mesh.colwise().minCoeff() + mesh.colwise().maxCoeff()) / 2;
  return mesh.rowwise() - centre;
}

// F colours: white at 0 → red at `scale` metres of mean corner distance, clamped.
std::vector<Eigen::Vector3f> error_colours(const RowMatrixXf& prediction, const RowMatrixXf& target,
                                           const FaceMatrix& faces, double scale) {
  const Eigen::VectorXf distance = (prediction - target).rowwise().norm();
  std::vector<Eigen::Vector3f> colours(static_cast<std::size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const float mean =
        (distance(faces(f, 0)) + distance(faces(f, 1)) + distance(faces(f, 2))) / 3.0f;
    const float t = std::clamp(static_cast<float>(mean / scale), 0.0f, 1.0f);
    colours[static_cast<std::size_t>(f)] = Eigen::Vector3f(1.0f, 1.0f - t, 1.0f - t);
  }
  return colours;
}

// Copies a cell's H×W×3 picture into the sheet at (column, row) of cells.
void place(std::vector<std::uint8_t>& sheet, int sheet_width, const std::vector<std::uint8_t>& cell,
           int cell_width, int cell_height, int column, int row) {
  for (int y = 0; y < cell_height; ++y) {
    const auto from = cell.begin() + 3 * y * cell_width;
    const auto to =
        sheet.begin() + 3 * ((row * cell_height + y) * sheet_width + column * cell_width);
    std::copy(from, from + 3 * cell_width, to);
  }
}

void draw_separators(std::vector<std::uint8_t>& sheet, int width, int height, int cell_width,
                     int cell_height) {
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if ((x > 0 && x % cell_width == 0) || (y > 0 && y % cell_height == 0))
        std::fill_n(sheet.begin() + 3 * (y * width + x), 3, kSeparator);
}

}  // namespace

void write_transfer_sheet(const std::filesystem::path& path,
                          const std::vector<TransferSheetRow>& rows, const FaceMatrix& faces,
                          const TransferSheetOptions& options) {
  if (rows.empty()) fail(path.string(), "a contact sheet needs at least one row");
  const int cw = options.cell_width, ch = options.cell_height;
  if (cw < 8 || ch < 8 || cw > kMaxImageSide / 4 ||
      ch * static_cast<long>(rows.size()) > kMaxImageSide)
    fail(path.string(), "cell size " + std::to_string(cw) + "x" + std::to_string(ch) + " for " +
                            std::to_string(rows.size()) +
                            " rows: expected cells of at least 8x8 "
                            "in a sheet of at most " +
                            std::to_string(kMaxImageSide) + " pixels a side");
  if (faces.rows() == 0 || faces.minCoeff() < 0 || faces.maxCoeff() >= rows.front().identity.rows())
    fail(path.string(),
         "faces: expected indices in [0, " + std::to_string(rows.front().identity.rows()) + ")");
  const int width = 4 * cw, height = ch * static_cast<int>(rows.size());
  std::vector<std::uint8_t> sheet(static_cast<std::size_t>(3) * width * height, 255);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const TransferSheetRow& row = rows[r];
    for (const RowMatrixXf* mesh : {&row.pose, &row.prediction, &row.target})
      if (row.identity.rows() != rows.front().identity.rows() ||
          mesh->rows() != row.identity.rows() || mesh->cols() != 3)
        fail(path.string(), "row " + std::to_string(r) + ": expected four V×3 meshes with V = " +
                                std::to_string(row.identity.rows()));
    // 1. Centred meshes; 2. one camera for the row.
    const std::array<RowMatrixXf, 4> meshes = {centred(row.identity), centred(row.pose),
                                               centred(row.prediction), centred(row.target)};
    RowMatrixXf all(4 * row.identity.rows(), 3);
    all << meshes[0], meshes[1], meshes[2], meshes[3];
    const Camera camera = fit_camera(View::kFront, all, cw, ch);
    // 3. The four cells.
    const std::vector<Eigen::Vector3f> errors =
        error_colours(meshes[2], meshes[3], faces, options.error_scale);
    for (int column = 0; column < 4; ++column) {
      Frame frame(cw, ch);
      rasterize(camera, meshes[static_cast<std::size_t>(column)], faces, frame);
      const std::vector<std::uint8_t> picture =
          column == 2 ? shade(frame, errors) : shade(frame, [&](int, int) {
            return column == 0 ? kIdentityColour : column == 1 ? kPoseColour : kTargetColour;
          });
      place(sheet, width, picture, cw, ch, column, static_cast<int>(r));
    }
  }
  draw_separators(sheet, width, height, cw, ch);
  write_png(path, width, height, sheet);
}

}  // namespace smplsynth::render
