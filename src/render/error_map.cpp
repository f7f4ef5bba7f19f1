#include "smplsynth/render/error_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/render/mesh_sheet.hpp"
#include "smplsynth/render/png.hpp"

namespace smplsynth::render {
namespace {

// "12.3 mm" for 0.0123 m: the report's precision (check.md).
std::string millimetres(double metres) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.1f mm", metres * 1e3);
  return text.data();
}

}  // namespace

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

void draw_error_legend(RgbImage& image, int x, int y, int width, const ErrorRamp& ramp) {
  fill_box(image, x, y, width, kErrorBarHeight, kSeparatorColour);
  for (int i = 0; i + 2 < width; ++i) {
    const double t = width > 3 ? static_cast<double>(i) / (width - 3) : 0.0;
    fill_box(image, x + 1 + i, y + 1, 1, kErrorBarHeight - 2,
             error_colour(ramp.low + (ramp.high - ramp.low) * t, ramp));
  }
  const int labels = y + kErrorBarHeight + 2;
  draw_text(image, x, labels, millimetres(ramp.low));
  const std::string high = millimetres(ramp.high);
  draw_text(image, x + width - text_width(high), labels, high);
}

RgbImage legend_band(int width, int legend_x, int legend_width, const ErrorRamp& ramp) {
  RgbImage band = blank_image(width, kLegendBandHeight);
  draw_error_legend(band, legend_x, kBandTitleTop + kTextHeight + 4, legend_width, ramp);
  return band;
}

void write_error_map_picture(const std::filesystem::path& path, const RowMatrixXf& vertices,
                             const FaceMatrix& faces, const Eigen::VectorXd& values,
                             const ErrorRamp& ramp, std::string_view title, int cell_width,
                             int cell_height, const body::BodyAxes& axes) {
  if (values.size() != vertices.rows())
    fail(path.string(), "expected " + std::to_string(vertices.rows()) + " per-vertex values, got " +
                            std::to_string(values.size()));
  if (!(ramp.low < ramp.high))
    fail(path.string(), "the error ramp must run from a low value to a higher one");
  if (faces.rows() == 0 || faces.minCoeff() < 0 || faces.maxCoeff() >= vertices.rows())
    fail(path.string(), "faces: expected indices in [0, " + std::to_string(vertices.rows()) + ")");
  const std::vector<Eigen::Vector3f> colours = face_error_colours(values, faces, ramp);
  RgbImage map =
      draw_mesh_sheet(path, {{{vertices, colours, View::kFront}, {vertices, colours, View::kBack}}},
                      faces, {cell_width, cell_height, axes});
  fill_box(map, 0, 0, map.width, 1, kSeparatorColour);  // the line under the band
  RgbImage band = legend_band(map.width, kBandMargin, map.width - 2 * kBandMargin, ramp);
  draw_text(band, kBandMargin, kBandTitleTop, title);
  const std::array pictures{std::move(band), std::move(map)};
  const RgbImage picture = stacked(pictures);
  write_png(path, picture.width, picture.height, picture.rgb);
}

}  // namespace smplsynth::render
