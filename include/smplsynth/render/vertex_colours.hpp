// Per-vertex colours for exported meshes: by body part, or by vertex order (the seed's Fig. 3,
// whose last row colours "vertices according to the value of the index").
#pragma once

#include <cstdint>
#include <span>

#include "smplsynth/core/matrix.hpp"

namespace smplsynth::render {

// V×3 8-bit RGB, one row per vertex.
using VertexColours = RowMatrixX<std::uint8_t>;

// Each vertex in its body part's colour (part_palette(), shade.hpp):
//   part  V body-part indices in [0, 24) (body::vertex_parts())
// Throws Error for an index outside [0, 24).
VertexColours part_colours(std::span<const std::int32_t> part);

// Vertex k of V in the colour of its index on a hue ramp: hue = 300° · k / (V − 1) at full
// saturation and value (red, yellow, green, cyan, blue, magenta), so that neighbouring indices
// get similar colours and the order shows as a gradient over the surface.
VertexColours order_colours(std::int64_t V);

}  // namespace smplsynth::render
