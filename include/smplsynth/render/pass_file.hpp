// The render passes as an EXR file (io/exr_file.hpp), and the statistics `smplsynth render
// --check` prints of any EXR file. Channels (docs/render.md), all float32, H×W:
//   depth                         metres along the view axis; +inf on background
//   normal.X, normal.Y, normal.Z  camera-space unit normal (x right, y up, z towards the viewer);
//                                 0 on background
//   part                          body-part index (SMPL joint, 0..23); −1 on background
//   vertex                        nearest vertex index; −1 on background (exact below 2^24)
//   object                        object id (identity 0, pose 1, target 2 for a dataset
//                                 triplet); −1 on background
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "smplsynth/io/exr_file.hpp"
#include "smplsynth/render/passes.hpp"

namespace smplsynth::render {

// The passes as EXR channels, named as above.
io::ExrImage pass_image(const Passes& passes);

// write_exr(path, pass_image(passes)): atomic; Error naming the file.
void write_pass_file(const std::filesystem::path& path, const Passes& passes);

// One channel's values, summarised.
struct ChannelStatistics {
  std::string name;
  io::ExrPixelType stored = io::ExrPixelType::kFloat;
  std::int64_t finite = 0;    // values that are neither NaN nor ±inf
  std::int64_t infinite = 0;  // ±inf
  std::int64_t nan = 0;
  double min = 0.0, max = 0.0;  // over the finite values (0 when there are none)
  double mean = 0.0;            // over the finite values, accumulated in double
};

// Per channel of `image`, in its order.
std::vector<ChannelStatistics> channel_statistics(const io::ExrImage& image);

}  // namespace smplsynth::render
