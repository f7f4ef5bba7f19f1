// Orthographic and pinhole cameras that look at meshes from a named view, and fits that frame them.
//
// Conventions (used by the whole render module):
//   world   SMPL axes (docs/design.md §3): y up, the body faces +z, the body's left is +x; metres.
//           A model of other axes (SMAL's: z up) is turned into them first (world_from_body).
//   camera  right-handed: x right, y up, z towards the viewer; the camera looks along −z.
//           p_camera = rotation · (p_world − centre).
//   image   H×W pixels (H rows, W columns), row-major, row 0 at the top; pixel (column c,
//           row r) covers [c, c+1) × [r, r+1) and is sampled at its centre (c + ½, r + ½).
//           orthographic: image x = W/2 + pixels_per_metre · p_camera.x,
//                         image y = H/2 − pixels_per_metre · p_camera.y;
//           pinhole (eye at `centre`):
//                         image x = W/2 + focal_pixels · p_camera.x / depth,
//                         image y = H/2 − focal_pixels · p_camera.y / depth.
//   depth   −p_camera.z: metres along the view axis from the camera plane (the plane through
//           `centre` facing the view); points with negative depth are behind the camera.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "smplsynth/body/family.hpp"
#include "smplsynth/body/model.hpp"
#include "smplsynth/core/named_values.hpp"

namespace smplsynth::render {

// Where the camera stands, in the body's terms. Each view's axes (camera ← world):
//   kFront  from +z looking along −z: right = +x (the body's left shows on the image's right, as
//           in a photograph of someone facing you), up = +y.
//   kSide   from +x (the body's left) looking along −x: right = −z (the body faces image-left),
//           up = +y.
//   kBack   from −z looking along +z: right = −x, up = +y.
//   kTop    from +y looking down along −y: right = +x, up = −z (the body's front at the image's
//           bottom): kFront tilted 90° over the head.
enum class View { kFront, kSide, kBack, kTop };

inline constexpr std::array<NamedValue<View>, 4> kViewNames{
    {{View::kFront, "front"}, {View::kSide, "side"}, {View::kBack, "back"}, {View::kTop, "top"}}};
inline std::string_view to_string(View view) { return name_of(kViewNames, view); }
// Error naming `field` for an unknown name, with a suggestion.
inline View parse_view(std::string_view name, std::string_view field) {
  return parse_named(kViewNames, name, field);
}

enum class Projection { kOrthographic, kPinhole };
inline constexpr std::array<NamedValue<Projection>, 2> kProjectionNames{
    {{Projection::kOrthographic, "orthographic"}, {Projection::kPinhole, "pinhole"}}};
inline std::string_view to_string(Projection projection) {
  return name_of(kProjectionNames, projection);
}
inline Projection parse_projection(std::string_view name, std::string_view field) {
  return parse_named(kProjectionNames, name, field);
}

// The world→camera rotation of `view` (rows: the camera's right, up and towards-viewer axes in
// world coordinates); a proper rotation (det = +1).
Eigen::Matrix3d view_rotation(View view);

// The rotation that turns a body of `axes` into the world's (SMPL's): p_world = R · p_model, so that
// every view sees any model as it sees SMPL's: view_rotation(kSide) · world_from_body(kSmalAxes)
// looks at an animal's left flank, standing, head towards the image's left. Rows: the model's
// left, up and forward axes; identity for kSmplAxes. `axes` must make a right-handed frame.
Eigen::Matrix3d world_from_body(const body::BodyAxes& axes);

// The world→camera rotation of a camera orbiting the body (the "custom" view): it looks at the
// body from the direction (sin a · cos e, sin e, cos a · cos e) with up as near +y as it can be:
//   azimuth    a, radians, about +y from the front (π/2: from +x, the side view; π: the back)
//   elevation  e, radians, in (−π/2, π/2): above the body for e > 0
// orbit_rotation(0, 0) is view_rotation(kFront). Throws Error for a non-finite angle or an
// elevation outside (−π/2, π/2) (straight down or up leaves "up" undefined; use kTop).
Eigen::Matrix3d orbit_rotation(double azimuth, double elevation);

// An orthographic or pinhole camera (conventions above).
struct Camera {
  Projection projection = Projection::kOrthographic;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world→camera, orthonormal, det +1
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();        // world point, metres: orthographic, the
                                                           // one that maps to the image centre at
                                                           // depth 0; pinhole, the eye
  double pixels_per_metre = 1.0;                           // orthographic scale, > 0
  double focal_pixels = 1.0;                               // pinhole focal length in pixels, > 0
  int width = 0;                                           // W pixels
  int height = 0;                                          // H pixels

  // (image x, image y, depth) of a world point: pixels from the image's left and top edges, and
  // metres from the camera plane. Pinhole: for depth ≤ 0 the image position is meaningless.
  Eigen::Vector3d project(const Eigen::Vector3d& world) const;
  // The world point at image position (x, y) and `depth` metres: project()'s inverse.
  Eigen::Vector3d unproject(double x, double y, double depth) const;
};

// A fitted pinhole camera sees at least this close, metres: its eye stands no nearer to the
// bounding box's near face.
inline constexpr double kMinPinholeStandoff = 0.1;

// The camera plane of a fitted camera stands this far in front of the nearest vertex, so that
// every vertex has depth ≥ 1 m (any distance works for an orthographic camera).
inline constexpr double kFitStandoff = 1.0;

// A camera for `view` that frames the bounding box of `vertices` in an H×W image:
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

// The same for any world→camera `rotation` (e.g. orbit_rotation()); fit_camera(view, ...) is
// fit_camera(view_rotation(view), ...).
Camera fit_camera(const Eigen::Matrix3d& rotation, const Eigen::Ref<const RowMatrixXf>& vertices,
                  int width, int height, double margin = 0.05);

// A pinhole camera with `rotation` and a vertical field of view of `fov_y` radians (in (0, π))
// that frames the bounding box of `vertices` (as fit_camera) in an H×W image:
// 1. focal_pixels = (H/2) / tan(fov_y/2); 2. the box in camera axes; 3. the eye on the axis
// through the box's centre across the view, at the distance d from the box's near face at which
// the near face's larger half-extent, in units of the usable half-image, fits:
// d = focal_pixels · max(half_x / (usable·W/2), half_y / (usable·H/2)), and at least
// kMinPinholeStandoff (points farther away than the near face project nearer the centre, so the
// whole box fits). Throws Error as fit_camera does, and for fov_y outside (0, π).
Camera fit_pinhole_camera(const Eigen::Matrix3d& rotation,
                          const Eigen::Ref<const RowMatrixXf>& vertices, int width, int height,
                          double fov_y, double margin = 0.05);

}  // namespace smplsynth::render
