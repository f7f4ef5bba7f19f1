#include "smplsynth/render/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth::render {
namespace {

constexpr std::string_view kWhere = "camera";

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

Eigen::Matrix3d world_from_body(const body::BodyAxes& axes) {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();
  rotation(0, axes.left) = 1.0;     // world x: the body's left
  rotation(1, axes.up) = 1.0;       // world y: up
  rotation(2, axes.forward) = 1.0;  // world z: where the body faces
  SMPLSYNTH_CHECK(rotation.determinant() == 1.0);
  return rotation;
}

Eigen::Matrix3d orbit_rotation(double azimuth, double elevation) {
  if (!std::isfinite(azimuth) || !(std::abs(elevation) < 0.5 * M_PI))
    fail("camera", "expected a finite azimuth and an elevation in (-90, 90) degrees, got " +
                               std::to_string(azimuth * 180.0 / M_PI) + " and " +
                               std::to_string(elevation * 180.0 / M_PI));
  // 1. The direction towards the viewer; 2. +y made orthogonal to it (never zero: |e| < π/2).
  const Eigen::Vector3d back(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                             std::cos(azimuth) * std::cos(elevation));
  const Eigen::Vector3d up = (Eigen::Vector3d::UnitY() - back.y() * back).normalized();
  return rotation_from_axes(up, back);
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d p = rotation * (world - centre);
  const double depth = -p.z();
  const double scale = projection == Projection::kPinhole ? focal_pixels / depth : pixels_per_metre;
  return {0.5 * width + scale * p.x(), 0.5 * height - scale * p.y(), depth};
}

Eigen::Vector3d Camera::unproject(double x, double y, double depth) const {
  const double scale = projection == Projection::kPinhole ? focal_pixels / depth : pixels_per_metre;
  const Eigen::Vector3d p((x - 0.5 * width) / scale, (0.5 * height - y) / scale, -depth);
  return rotation.transpose() * p + centre;
}

namespace {

// The bounding box of `vertices` in the axes of `rotation` (V×3 · 3×3 → V×3).
struct CameraBox {
  Eigen::RowVector3d low;
  Eigen::RowVector3d high;
};

CameraBox camera_box(const Eigen::Matrix3d& rotation,
                     const Eigen::Ref<const RowMatrixXf>& vertices) {
  const Eigen::MatrixX3d in_camera = vertices.cast<double>() * rotation.transpose();
  return {in_camera.colwise().minCoeff(), in_camera.colwise().maxCoeff()};
}

}  // namespace

Camera fit_camera(View view, const Eigen::Ref<const RowMatrixXf>& vertices, int width, int height,
                  double margin) {
  return fit_camera(view_rotation(view), vertices, width, height, margin);
}

Camera fit_camera(const Eigen::Matrix3d& rotation, const Eigen::Ref<const RowMatrixXf>& vertices,
                  int width, int height, double margin) {
  check_arguments(vertices, width, height, margin);
  Camera camera;
  camera.width = width;
  camera.height = height;

  // 1. The view's rotation.
  camera.rotation = rotation;

  // 2. The bounding box in camera axes.
  const auto [low, high] = camera_box(rotation, vertices);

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

Camera fit_pinhole_camera(const Eigen::Matrix3d& rotation,
                          const Eigen::Ref<const RowMatrixXf>& vertices, int width, int height,
                          double fov_y, double margin) {
  check_arguments(vertices, width, height, margin);
  if (!(fov_y > 0.0 && fov_y < M_PI))
    fail("camera",
         "field of view: expected (0, 180) degrees, got " + std::to_string(fov_y * 180.0 / M_PI));
  Camera camera;
  camera.projection = Projection::kPinhole;
  camera.width = width;
  camera.height = height;
  camera.rotation = rotation;

  // 1. The focal length of the field of view.
  camera.focal_pixels = 0.5 * height / std::tan(0.5 * fov_y);

  // 2. The bounding box in camera axes.
  const auto [low, high] = camera_box(rotation, vertices);

  // 3. The distance at which the near face fits inside the margins, and the eye there.
  const double usable = 1.0 - 2.0 * margin;
  const double fit = std::max(0.5 * (high.x() - low.x()) / (usable * 0.5 * width),
                              0.5 * (high.y() - low.y()) / (usable * 0.5 * height));
  const double standoff = std::max(kMinPinholeStandoff, camera.focal_pixels * fit);
  const Eigen::Vector3d eye_in_camera(0.5 * (low.x() + high.x()), 0.5 * (low.y() + high.y()),
                                      high.z() + standoff);
  camera.centre = rotation.transpose() * eye_in_camera;
  return camera;
}

}  // namespace smplsynth::render
