// The G-buffer passes of a scene seen by a camera: per pixel, depth, camera-space normal, body
// part, nearest vertex and object. What `smplsynth render` writes into one EXR file per view
// (render/pass_file.hpp, docs/render.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "smplsynth/core/named_values.hpp"
#include "smplsynth/render/camera.hpp"
#include "smplsynth/render/rasterizer.hpp"

namespace smplsynth::render {

// One mesh of a scene.
struct SceneObject {
  RowMatrixXf vertices;                   // V×3 world positions, metres
  FaceMatrix faces;                       // F×3 vertex indices in [0, V)
  std::vector<std::int32_t> vertex_part;  // V body-part indices (body::vertex_parts()), or empty:
                                          // the part pass shows −1 on this object
  int id = 0;                             // its value in the object pass, ≥ 0
};

// Which backend finds the visible surface. Both fill the same Frame (rasterizer.hpp).
enum class Method { kRaster, kEmbree };
inline constexpr std::array<NamedValue<Method>, 2> kMethodNames{
    {{Method::kRaster, "raster"}, {Method::kEmbree, "embree"}}};
inline std::string_view to_string(Method method) { return name_of(kMethodNames, method); }
// Error naming `field` for an unknown name, with a suggestion.
inline Method parse_method(std::string_view name, std::string_view field) {
  return parse_named(kMethodNames, name, field);
}

// Every buffer H×W, row-major, row 0 at the top.
struct Passes {
  Frame frame;                       // depth (metres, +inf background), camera-space normal,
                                     // face, object (−1 background)
  std::vector<std::int32_t> part;    // body-part index of `vertex`, −1 on background and on
                                     // objects without parts
  std::vector<std::int32_t> vertex;  // index, in its object's mesh, of the visible face's corner
                                     // nearest (in 3D) to the surface point seen; −1 background
};

// The passes of `objects` seen by `camera`:
// 1. the visible surface per pixel (rasterize(), or Embree ray casting), each object drawn with
// its id; 2. per covered pixel, the surface point = camera.unproject(pixel centre, depth), and
// the corner of the visible face nearest to it → vertex; 3. part = vertex_part[vertex].
// Throws Error for what rasterize() refuses, a vertex_part whose size is neither 0 nor V, two
// objects with one id, and (kEmbree) an Embree error.
Passes render_passes(const Camera& camera, std::span<const SceneObject> objects,
                     Method method = Method::kRaster);

}  // namespace smplsynth::render
