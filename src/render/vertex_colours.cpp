#include "smplsynth/render/vertex_colours.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/render/shade.hpp"

namespace smplsynth::render {
namespace {

std::uint8_t to_byte(double value) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
}

// HSV with s = v = 1: hue in degrees, [0, 360).
Eigen::Vector3d hue_to_rgb(double hue) {
  const double h = hue / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  switch (static_cast<int>(h) % 6) {
    case 0:
      return {1, x, 0};
    case 1:
      return {x, 1, 0};
    case 2:
      return {0, 1, x};
    case 3:
      return {0, x, 1};
    case 4:
      return {x, 0, 1};
    default:
      return {1, 0, x};
  }
}

}  // namespace

VertexColours part_colours(std::span<const std::int32_t> part) {
  VertexColours colours(Eigen::Index(part.size()), 3);
  for (std::size_t v = 0; v < part.size(); ++v) {
    if (part[v] < 0)
      fail("render", "vertex " + std::to_string(v) + " has part " + std::to_string(part[v]) +
                         ", expected a joint (0 or more)");
    const Eigen::Vector3f colour = part_colour(part[v]);
    for (int c = 0; c < 3; ++c)
      colours(Eigen::Index(v), c) = to_byte(colour[c]);
  }
  return colours;
}

VertexColours order_colours(std::int64_t V) {
  VertexColours colours(V, 3);
  for (std::int64_t k = 0; k < V; ++k) {
    const double t = V > 1 ? double(k) / double(V - 1) : 0.0;
    const Eigen::Vector3d rgb = hue_to_rgb(300.0 * t);
    for (int c = 0; c < 3; ++c)
      colours(k, c) = to_byte(rgb[c]);
  }
  return colours;
}

}  // namespace smplsynth::render
