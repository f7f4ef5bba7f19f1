// A CPU z-buffer rasterizer for triangle meshes seen by an orthographic or pinhole Camera: per
// pixel, the nearest surface's depth, smooth normal, face and object. Coordinates as in
// camera.hpp.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "smplsynth/render/camera.hpp"

namespace smplsynth::render {

// The largest image side rasterize() accepts, in pixels.
inline constexpr int kMaxImageSide = 1 << 15;

// What the camera sees, per pixel; every buffer is H×W, row-major, row 0 at the top
// (index = row · W + column). A new frame is all background.
struct Frame {
  Frame() = default;
  // An H×W frame of background: depth +inf, normal 0, face −1, object −1.
  Frame(int width, int height);

  int width = 0;                        // W pixels
  int height = 0;                       // H pixels
  std::vector<float> depth;             // metres along the view axis from the camera plane;
                                        // +inf = background
  std::vector<Eigen::Vector3f> normal;  // camera-space unit normal of the surface as the mesh
                                        // orients it (it may face away from the camera where
                                        // the inside of an open or inverted mesh shows); 0 on
                                        // background
  std::vector<int> face;                // index of the visible face in its mesh, or −1
  std::vector<int> object;              // object_id of the mesh that face belongs to, or −1

  bool covered(int index) const { return face[index] >= 0; }
};

// Draws one mesh into `frame`, keeping per pixel the nearest surface; call it once per mesh to
// draw several into one frame (`object_id` tells them apart).
//   camera     the view; its width and height must equal the frame's
//   vertices   V×3 world positions, metres
//   faces      F×3 vertex indices in [0, V); counter-clockwise seen from outside = outward
//   object_id  stored in frame.object where this mesh is visible; ≥ 0
// Steps, per face: 1. project its vertices (camera.hpp) and snap them to 1/256 pixel;
// 2. cover the pixels whose centres lie inside the projected triangle, deciding centres exactly
// on an edge by the top-left rule (Direct3D's: a pixel on an edge shared by two faces is drawn
// once, by exactly one of them); 3. interpolate depth with perspective-correct barycentric
// weights (screen-space weights s_k; for a pinhole camera w_k = (s_k/depth_k) / Σ_j s_j/depth_j,
// for an orthographic one w_k = s_k) and keep the pixel when it is in front of the camera
// (depth ≥ 0) and strictly nearer than what the frame holds (equal depth: the earlier draw
// stays); 4. interpolate the area-weighted vertex normals with the same weights and normalise
// (a face whose vertex normals cancel gets its own face normal).
// Both windings are drawn (no back-face culling); degenerate faces (zero projected area),
// faces with a vertex more than 2^21 pixels (two million) from the image, and for a pinhole
// camera faces with a vertex less than 1e-6 m in front of the eye (nothing is clipped), draw
// nothing: the snapped edge tests are exact 64-bit integer arithmetic within that range.
// Throws Error for a camera/frame size mismatch, an image side outside [1, kMaxImageSide], a
// pixels_per_metre or focal_pixels that is not positive and finite, a non-3-column vertex matrix,
// NaN or infinite vertices, face indices out of range, or a negative object_id.
void rasterize(const Camera& camera, const Eigen::Ref<const RowMatrixXf>& vertices,
               const FaceMatrix& faces, Frame& frame, int object_id = 0);

// The checks rasterize() makes before drawing, for backends that draw the same meshes another
// way (Embree): throws the same Errors.
void check_draw(const Camera& camera, const Eigen::Ref<const RowMatrixXf>& vertices,
                const FaceMatrix& faces, const Frame& frame, int object_id);

}  // namespace smplsynth::render
