#include "smplsynth/render/shade.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth::render {
namespace {

// part_palette(), as 0xRRGGBB: see shade.hpp for how it was chosen.
constexpr std::array<std::uint32_t, kPaletteSize> kPartColours = {
    0xdd3333, 0x00ee00, 0x2222ff, 0x00ccff, 0x556611, 0xee88ee, 0xffcc00, 0x44eeaa,
    0xeebbaa, 0x0055aa, 0xff00ff, 0x774455, 0x116666, 0xff0088, 0x99cc33, 0xaa6600,
    0x6666ff, 0xbbaadd, 0x991177, 0x99ddcc, 0xee7799, 0xccbb66, 0x009933, 0x9911bb};

std::uint8_t to_byte(float value) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f));
}

// The colour of covered pixel `index` (row · W + column), RGB in [0, 1].
using PixelColour = std::function<Eigen::Vector3f(std::size_t index)>;

std::vector<std::uint8_t> shade_pixels(const Frame& frame, const PixelColour& colour,
                                       const ShadeOptions& options) {
  const std::size_t pixels = std::size_t(std::max(frame.width, 0)) * std::max(frame.height, 0);
  if (frame.face.size() != pixels || frame.normal.size() != pixels || frame.object.size() != pixels)
    fail("render", "frame: expected " + std::to_string(frame.width) + "x" +
                      std::to_string(frame.height) + " buffers, got " +
                      std::to_string(frame.face.size()) + " faces, " +
                      std::to_string(frame.normal.size()) + " normals and " +
                      std::to_string(frame.object.size()) + " objects");
  std::vector<std::uint8_t> rgb(3 * pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    Eigen::Vector3f value = options.background;
    if (frame.face[i] >= 0) {
      // Lambert under a head-light along +z, lit from both sides, plus ambient.
      const float lambert = std::min(std::abs(frame.normal[i].z()), 1.0f);
      const float light = options.ambient + (1.0f - options.ambient) * lambert;
      value = colour(i) * light;
    }
    for (int c = 0; c < 3; ++c)
      rgb[3 * i + c] = to_byte(value[c]);
  }
  return rgb;
}

}  // namespace

std::vector<std::uint8_t> shade(const Frame& frame, const FaceColour& colour,
                                const ShadeOptions& options) {
  return shade_pixels(
      frame, [&](std::size_t i) { return colour(frame.object[i], frame.face[i]); }, options);
}

std::vector<std::uint8_t> shade_parts(const Frame& frame, std::span<const std::int32_t> part,
                                      const ShadeOptions& options) {
  if (part.size() != frame.face.size())
    fail("render", "part: expected " + std::to_string(frame.face.size()) +
                            " entries (H×W), got " + std::to_string(part.size()));
  for (std::int32_t p : part)
    if (p < -1) fail("render", "part: expected indices of -1 or more, got " + std::to_string(p));
  const Eigen::Vector3f grey = Eigen::Vector3f::Constant(0.7f);
  return shade_pixels(
      frame, [&](std::size_t i) { return part[i] >= 0 ? part_colour(part[i]) : grey; }, options);
}

std::vector<std::uint8_t> shade(const Frame& frame, std::span<const Eigen::Vector3f> face_colour,
                                const ShadeOptions& options) {
  const int max_face =
      frame.face.empty() ? -1 : *std::max_element(frame.face.begin(), frame.face.end());
  if (max_face >= 0 && static_cast<std::size_t>(max_face) >= face_colour.size())
    fail("render", "face_colour: expected a colour for every visible face (at least " +
                      std::to_string(max_face + 1) + "), got " +
                      std::to_string(face_colour.size()));
  return shade(
      frame, [&](int, int face) { return face_colour[static_cast<std::size_t>(face)]; }, options);
}

std::array<Eigen::Vector3f, kPaletteSize> part_palette() {
  std::array<Eigen::Vector3f, kPaletteSize> palette;
  for (int j = 0; j < kPaletteSize; ++j) {
    const std::uint32_t hex = kPartColours[j];
    palette[j] =
        Eigen::Vector3f(float((hex >> 16) & 0xFF), float((hex >> 8) & 0xFF), float(hex & 0xFF)) /
        255.0f;
  }
  return palette;
}

Eigen::Vector3f part_colour(int joint) {
  static const std::array<Eigen::Vector3f, kPaletteSize> palette = part_palette();
  SMPLSYNTH_CHECK(joint >= 0);
  return palette[static_cast<std::size_t>(joint % kPaletteSize)];
}

}  // namespace smplsynth::render
