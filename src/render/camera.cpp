#include "smplsynth/render/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth::render {
namespace {

constexpr std::string_view kWhere = "fit_camera";

// Rows right, up, back (towards the viewer) in world coordinates; right = up × back.
Eigen::Matrix3d rotation_from_axes(const Eigen::Vector3d& up, const Eigen::Vector3d& back) {
  Eigen::Matrix3d rotation;
  rotation.row(0) = up.cross(back);
  rotation.row(1) = up;
  rotation.row(2) = back;
  return rotation;
}

void check_arguments(const Eigen::Ref<const RowMatrixXf>& vertices, int width, int height,
                     double margin) {
  if (vertices.cols() != 3)
    fail(kWhere, "vertices: expected (V,3), got " + std::to_string(vertices.cols()) + " columns");
  if (vertices.rows() == 0) fail(kWhere, "vertices: expected at least one vertex, got none");
  if (!vertices.allFinite()) fail(kWhere, "vertices: contain NaN or infinity");
  if (width <= 0 || height <= 0)
    fail(kWhere, "image size: expected positive width and height, got " + std::to_string(width) +
                     "x" + std::to_string(height));
  if (!(margin >= 0.0 && margin < 0.5))
    fail(kWhere, "margin: expected a fraction in [0, 0.5), got " + std::to_string(margin));
}

// The largest scale at which a box of `extent` metres fits into `pixels`, or +inf for a box of
// no extent (it fits at any scale).
double fitting_scale(double pixels, double extent) {
  return extent > 0.0 ? pixels / extent : std::numeric_limits<double>::infinity();
}

}  // namespace

std::string_view to_string(View view) {
  switch (view) {
    case View::kFront:
      return "front";
    case View::kSide:
      return "side";
    case View::kBack:
      return "back";
    case View::kTop:
      return "top";
  }
  return "unknown";
}

Eigen::Matrix3d view_rotation(View view) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  switch (view) {
    case View::kFront:
      return rotation_from_axes(y, z);
    case View::kSide:
      return rotation_from_axes(y, x);
    case View::kBack:
      return rotation_from_axes(y, -z);
    case View::kTop:
      return rotation_from_axes(-z, y);
  }
  detail::check_failed("view_rotation: a View value outside the enum", __FILE__, __LINE__);
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d p = rotation * (world - centre);
  return {0.5 * width + pixels_per_metre * p.x(), 0.5 * height - pixels_per_metre * p.y(), -p.z()};
}

Camera fit_camera(View view, const Eigen::Ref<const RowMatrixXf>& vertices, int width, int height,
                  double margin) {
  check_arguments(vertices, width, height, margin);
  Camera camera;
  camera.width = width;
  camera.height = height;

  // 1. The view's rotation.
  camera.rotation = view_rotation(view);

  // 2. The bounding box in camera axes (V×3 · 3×3 → V×3).
  const Eigen::MatrixX3d in_camera = vertices.cast<double>() * camera.rotation.transpose();
  const Eigen::RowVector3d low = in_camera.colwise().minCoeff();
  const Eigen::RowVector3d high = in_camera.colwise().maxCoeff();

  // 3. Centred across the view, kFitStandoff in front of the near face (camera z grows towards
  // the viewer, so the near face is the largest z).
  const Eigen::Vector3d centre_in_camera(0.5 * (low.x() + high.x()), 0.5 * (low.y() + high.y()),
                                         high.z() + kFitStandoff);
  camera.centre = camera.rotation.transpose() * centre_in_camera;

  // 4. The scale at which the box fills the image inside the margins on its tighter axis.
  const double usable = 1.0 - 2.0 * margin;
  const double scale = std::min(fitting_scale(usable * width, high.x() - low.x()),
                                fitting_scale(usable * height, high.y() - low.y()));
  camera.pixels_per_metre = std::isfinite(scale) ? scale : usable * std::min(width, height);
  return camera;
}

}  // namespace smplsynth::render
