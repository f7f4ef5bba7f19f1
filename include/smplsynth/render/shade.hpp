// Turns a Frame into an RGB picture: flat colours per face, Lambert shading under a head-light,
// a white background; and a palette for SMPL's 24 body parts.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/render/rasterizer.hpp"

namespace smplsynth::render {

// The colour of face `face` of the mesh drawn as `object` (Frame::face, Frame::object): RGB in
// [0, 1] (values outside are clamped).
using FaceColour = std::function<Eigen::Vector3f(int object, int face)>;

struct ShadeOptions {
  Eigen::Vector3f background = Eigen::Vector3f::Ones();  // RGB in [0, 1]: white
  float ambient = 0.2f;  // the light a surface gets whatever its orientation, in [0, 1]
};

// An H×W×3 8-bit RGB image (row 0 at the top) of `frame`:
//   pixel = colour · (ambient + (1 − ambient) · |n_z|)
// where n is the pixel's camera-space normal and the light comes from the camera (a head-light,
// along +z). |n_z| lights both sides, so insides seen through holes are not black. Shading is
// applied to the colour values directly (no gamma), so a surface facing the camera shows its
// colour exactly. Background pixels (face −1) get options.background. Throws Error when the
// frame's buffers do not hold H×W pixels.
std::vector<std::uint8_t> shade(const Frame& frame, const FaceColour& colour,
                                const ShadeOptions& options = {});

// The same with one colour per face, shared by every object drawn (e.g. several bodies of one
// model):
//   face_colour  F colours, RGB in [0, 1]; F must exceed every face index in the frame
// Throws Error when a visible face has no colour.
std::vector<std::uint8_t> shade(const Frame& frame, std::span<const Eigen::Vector3f> face_colour,
                                const ShadeOptions& options = {});

// The preview of the render passes: each pixel in the colour of its body part (part_palette();
// part −1 on a covered pixel, a mesh without parts, in neutral grey 0.7), shaded as above:
//   part  H×W body-part indices (Passes::part)
// Throws Error as shade() does, and when `part` does not hold H×W entries or names a part below
// −1.
std::vector<std::uint8_t> shade_parts(const Frame& frame, std::span<const std::int32_t> part,
                                      const ShadeOptions& options = {});

// 24 distinct colours, entry j for SMPL joint j's body part (docs/design.md §4), RGB in [0, 1].
// Chosen once by greedy farthest-point sampling in CIELAB (D65), the way Glasbey et al. build
// categorical palettes ("Colour displays for categorical images", 2007): candidates are the
// sRGB colours with channels in steps of 17/255 whose L* lies in [35, 85] (visible on white,
// not black) and whose chroma is ≥ 20 (not grey); the first is the candidate nearest
// (0.85, 0.2, 0.2), and each next one the candidate farthest from all chosen so far. Any two
// differ by ΔE*ab ≥ 35, each left/right pair (consecutive joints) by ≥ 63.
inline constexpr int kPaletteSize = 24;
std::array<Eigen::Vector3f, kPaletteSize> part_palette();
// The colour of joint j's part (j ≥ 0) in a tree of any size: palette entry j mod 24, so SMPL's
// joints keep their colours and the fingers of SMPL+H or the tail of SMAL repeat them.
Eigen::Vector3f part_colour(int joint);

}  // namespace smplsynth::render
