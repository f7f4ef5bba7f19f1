// Per-vertex errors drawn on a mesh, white at a low value through red at a high one: the colours
// of the transfer contact sheet's prediction (0 to 5 cm), and `smplsynth check`'s error maps (a
// coloured PLY and a front/back picture of the model's rest mesh, from the map's smallest value to
// its largest).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "smplsynth/body/family.hpp"
#include "smplsynth/core/matrix.hpp"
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

// The mesh seen from the front and from the back, side by side (2 · cell_width × cell_height),
// coloured per face by face_error_colours: an RGB PNG written atomically. Throws Error as
// write_mesh_sheet does, for values that are not V, and for a ramp with low ≥ high.
//   vertices  V×3, metres (e.g. the model's v_template)
//   axes      the model's (world_from_body): front and back are the body's, a SMAL animal stands
void write_error_map_picture(const std::filesystem::path& path, const RowMatrixXf& vertices,
                             const FaceMatrix& faces, const Eigen::VectorXd& values,
                             const ErrorRamp& ramp, int cell_width = 256, int cell_height = 400,
                             const body::BodyAxes& axes = body::kSmplAxes);

}  // namespace smplsynth::render
