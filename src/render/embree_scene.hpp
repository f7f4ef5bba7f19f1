// Embree 3 ray casting behind render_passes(..., Method::kEmbree) (internal to the render module):
// the same Frame as rasterize() fills, from one primary ray per pixel centre.
#pragma once

#include <span>

#include "smplsynth/render/camera.hpp"
#include "smplsynth/render/passes.hpp"
#include "smplsynth/render/rasterizer.hpp"

namespace smplsynth::render::detail {

// Fills `frame` (H×W like the camera, all background) with the nearest hit per pixel:
// 1. one Embree triangle geometry per object (its vertices in world axes, shared with Embree as
// float32 V×3 rows; geometry id = the object's position in `objects`), one scene, committed
// (BVH build); 2. per pixel centre a ray: orthographic, from the camera plane along the view
// axis; pinhole, from the eye through the pixel; hits with depth ≥ 0 count; 3. depth = the hit's
// distance along the view axis; normal = the area-weighted vertex normals (vertex_normals.hpp)
// interpolated with the hit's barycentric weights, in camera axes and normalised (the face normal
// where they cancel); face = the primitive id; object = the object's id.
// Throws Error for what rasterize() refuses and for an Embree error (named by Embree's code).
void cast_rays(const Camera& camera, std::span<const SceneObject> objects, Frame& frame);

}  // namespace smplsynth::render::detail
