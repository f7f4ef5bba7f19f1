#include "smplsynth/render/error_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/render/mesh_sheet.hpp"

namespace smplsynth::render {

Eigen::Vector3f error_colour(double value, const ErrorRamp& ramp) {
  const auto t =
      static_cast<float>(std::clamp((value - ramp.low) / (ramp.high - ramp.low), 0.0, 1.0));
  return {1.0f, 1.0f - t, 1.0f - t};
}

std::vector<Eigen::Vector3f> face_error_colours(const Eigen::VectorXd& values,
                                                const FaceMatrix& faces, const ErrorRamp& ramp) {
  std::vector<Eigen::Vector3f> colours(static_cast<std::size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    colours[static_cast<std::size_t>(f)] =
        error_colour((values(faces(f, 0)) + values(faces(f, 1)) + values(faces(f, 2))) / 3.0, ramp);
  return colours;
}

VertexColours vertex_error_colours(const Eigen::VectorXd& values, const ErrorRamp& ramp) {
  VertexColours colours(values.size(), 3);
  for (Eigen::Index v = 0; v < values.size(); ++v) {
    const Eigen::Vector3f c = error_colour(values(v), ramp);
    for (int k = 0; k < 3; ++k)
      colours(v, k) = static_cast<std::uint8_t>(std::lround(c(k) * 255.0f));
  }
  return colours;
}

void write_error_map_picture(const std::filesystem::path& path, const RowMatrixXf& vertices,
                             const FaceMatrix& faces, const Eigen::VectorXd& values,
                             const ErrorRamp& ramp, int cell_width, int cell_height,
                             const body::BodyAxes& axes) {
  if (values.size() != vertices.rows())
    fail(path.string(), "expected " + std::to_string(vertices.rows()) + " per-vertex values, got " +
                            std::to_string(values.size()));
  if (!(ramp.low < ramp.high))
    fail(path.string(), "the error ramp must run from a low value to a higher one");
  if (faces.rows() == 0 || faces.minCoeff() < 0 || faces.maxCoeff() >= vertices.rows())
    fail(path.string(), "faces: expected indices in [0, " + std::to_string(vertices.rows()) + ")");
  const std::vector<Eigen::Vector3f> colours = face_error_colours(values, faces, ramp);
  write_mesh_sheet(path, {{{vertices, colours, View::kFront}, {vertices, colours, View::kBack}}},
                   faces, {cell_width, cell_height, axes});
}

}  // namespace smplsynth::render
