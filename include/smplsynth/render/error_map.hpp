// Per-vertex errors drawn on a mesh, white at a low value through red at a high one: the colours
// of the transfer contact sheet's prediction (0 to 5 cm), and `smplsynth check`'s error maps (a
// coloured PLY and a front/back picture of the model's rest mesh, from the map's smallest value to
// its largest); and the legend that tells a picture's colours in millimetres.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string_view>
#include <vector>

#include "smplsynth/body/family.hpp"
#include "smplsynth/core/matrix.hpp"
#include "smplsynth/render/image.hpp"
#include "smplsynth/render/text.hpp"
#include "smplsynth/render/vertex_colours.hpp"

namespace smplsynth::render {

// The values a ramp spans, in the values' unit: white at low, red at high (low < high).
struct ErrorRamp {
  double low = 0.0;
  double high = 1.0;
};

// RGB (1, 1 − t, 1 − t) with t = clamp((value − low) / (high − low), 0, 1).
Eigen::Vector3f error_colour(double value, const ErrorRamp& ramp);

// F face colours: each face's mean of its corners' values on the ramp.
//   values  V per-vertex values (e.g. metres of error);  faces  F×3 indices in [0, V)
std::vector<Eigen::Vector3f> face_error_colours(const Eigen::VectorXd& values,
                                                const FaceMatrix& faces, const ErrorRamp& ramp);

// V 8-bit vertex colours on the ramp (for io::export_mesh).
VertexColours vertex_error_colours(const Eigen::VectorXd& values, const ErrorRamp& ramp);

// The legend of a ramp of errors in metres: a colour bar kErrorBarHeight pixels high with its
// top-left corner at (x, y), `width` pixels wide (≥ 3), grey-edged, white (ramp.low) on the left
// through red (ramp.high) on the right, interior column i of the width − 2 showing
// error_colour(low + (high − low) · i / (width − 3)); under it the ends' values in millimetres
// to 0.1 mm ("0.0 mm" under the left end, "50.0 mm" ending under the right one). Clipped to the
// image as draw_text is.
inline constexpr int kErrorBarHeight = 8;
inline constexpr int kErrorLegendHeight = kErrorBarHeight + 2 + kTextHeight;  // bar, gap, labels
void draw_error_legend(RgbImage& image, int x, int y, int width, const ErrorRamp& ramp);

// A header band for a picture of errors: white, W × kLegendBandHeight pixels, with the ramp's
// legend (draw_error_legend, metres) at (legend_x, kBandTitleTop + kTextHeight + 4), legend_width
// wide; its first line of text, from y = kBandTitleTop, is left for titles. Its users keep
// kBandMargin pixels left of a title and on both sides of a legend.
inline constexpr int kBandTitleTop = 3;
inline constexpr int kBandMargin = 8;
inline constexpr int kLegendBandHeight = kBandTitleTop + kTextHeight + 4 + kErrorLegendHeight + 3;
RgbImage legend_band(int width, int legend_x, int legend_width, const ErrorRamp& ramp);

// The mesh seen from the front and from the back, side by side (2 · cell_width × cell_height),
// coloured per face by face_error_colours, under a legend_band with `title` (e.g. which errors
// of which split) and the ramp's legend: an RGB PNG written atomically, 2 · cell_width ×
// (kLegendBandHeight + cell_height) pixels. Throws Error as write_mesh_sheet does, for values
// that are not V, for a ramp with low ≥ high, and for a title that is not UTF-8.
//   vertices  V×3, metres (e.g. the model's v_template)
//   values    V per-vertex errors, metres (the legend writes them in mm)
//   axes      the model's (world_from_body): front and back are the body's, a SMAL animal stands
void write_error_map_picture(const std::filesystem::path& path, const RowMatrixXf& vertices,
                             const FaceMatrix& faces, const Eigen::VectorXd& values,
                             const ErrorRamp& ramp, std::string_view title, int cell_width = 256,
                             int cell_height = 400, const body::BodyAxes& axes = body::kSmplAxes);

}  // namespace smplsynth::render
