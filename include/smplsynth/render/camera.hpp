// An orthographic camera that looks at meshes from a named view, and a fit that frames them.
//
// Conventions (used by the whole render module):
//   world   SMPL axes (DESIGN.md §3): y up, the body faces +z, the body's left is +x; metres.
//   camera  right-handed: x right, y up, z towards the viewer; the camera looks along −z.
//           p_camera = rotation · (p_world − centre).
//   image   W×H pixels, row-major, row 0 at the top; pixel (column c, row r) covers
//           [c, c+1) × [r, r+1) and is sampled at its centre (c + ½, r + ½).
//           image x = W/2 + pixels_per_metre · p_camera.x,
//           image y = H/2 − pixels_per_metre · p_camera.y,
//   depth   −p_camera.z: metres along the view axis from the camera plane (the plane through
//           `centre` facing the view); points with negative depth are behind the camera.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "smplsynth/body/model.hpp"

namespace smplsynth::render {

using body::FaceMatrix;
using body::RowMatrixXf;

// Where the camera stands, in the body's terms. Each view's axes (camera ← world):
//   kFront  from +z looking along −z: right = +x (the body's left shows on the image's right, as
//           in a photograph of someone facing you), up = +y.
//   kSide   from +x (the body's left) looking along −x: right = −z (the body faces image-left),
//           up = +y.
//   kBack   from −z looking along +z: right = −x, up = +y.
//   kTop    from +y looking down along −y: right = +x, up = −z (the body's front at the image's
//           bottom): kFront tilted 90° over the head.
enum class View { kFront, kSide, kBack, kTop };

// "front", "side", "back", "top".
std::string_view to_string(View view);

// The world→camera rotation of `view` (rows: the camera's right, up and towards-viewer axes in
// world coordinates); a proper rotation (det = +1).
Eigen::Matrix3d view_rotation(View view);

// An orthographic camera (conventions above).
struct Camera {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world→camera, orthonormal, det +1
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();        // world point, metres, that maps to the
                                                           // image centre at depth 0
  double pixels_per_metre = 1.0;                           // > 0
  int width = 0;                                           // W pixels
  int height = 0;                                          // H pixels

  // (image x, image y, depth) of a world point: pixels from the image's left and top edges, and
  // metres from the camera plane.
  Eigen::Vector3d project(const Eigen::Vector3d& world) const;
};

// The camera plane of a fitted camera stands this far in front of the nearest vertex, so that
// every vertex has depth ≥ 1 m (any distance works for an orthographic camera).
inline constexpr double kFitStandoff = 1.0;

// A camera for `view` that frames the bounding box of `vertices` in a W×H image:
//   vertices  V×3 world positions, metres (several meshes' vertices may be stacked)
//   margin    the fraction of the image's width and height left empty on each side, in [0, 0.5)
// Steps: 1. rotation = view_rotation(view); 2. the vertices' bounding box in camera axes;
// 3. centre = the box's centre across the view, kFitStandoff in front of its near face;
// 4. pixels_per_metre = the largest scale at which the box fits inside the margins (a box of
// zero width and height — one point — gets the scale that frames one metre).
// Throws Error for no vertices, a column count other than 3, NaN or infinite positions, a
// non-positive size or a margin outside [0, 0.5).
Camera fit_camera(View view, const Eigen::Ref<const RowMatrixXf>& vertices, int width, int height,
                  double margin = 0.05);

}  // namespace smplsynth::render
