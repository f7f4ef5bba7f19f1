// RGB pictures in memory, for composing a sheet (its pictures, header bands, text) before it is
// written as a PNG (png.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace smplsynth::render {

// W×H pixels of 8-bit RGB.
struct RgbImage {
  int width = 0;                  // W
  int height = 0;                 // H
  std::vector<std::uint8_t> rgb;  // H×W×3 bytes, row-major, row 0 at the top (as shade() gives)
};

// A W×H picture of one colour (RGB in [0, 1], clamped): white unless told otherwise.
RgbImage blank_image(int width, int height,
                     const Eigen::Vector3f& colour = Eigen::Vector3f::Ones());

// Colours the pixels of the box [x, x + width) × [y, y + height) that lie in the image (so a box
// partly or wholly outside is clipped, not an error).
void fill_box(RgbImage& image, int x, int y, int width, int height, const Eigen::Vector3f& colour);

// The pictures one under another, in order, left-aligned: W = the widest, H = the sum of their
// heights; what a narrower picture leaves on its right is white.
RgbImage stacked(std::span<const RgbImage> pictures);

}  // namespace smplsynth::render
