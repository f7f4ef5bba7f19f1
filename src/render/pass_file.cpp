#include "smplsynth/render/pass_file.hpp"

#include <algorithm>
#include <cmath>

namespace smplsynth::render {
namespace {

template <class Integer>
std::vector<float> to_float(const std::vector<Integer>& values) {
  return std::vector<float>(values.begin(), values.end());
}

std::vector<float> normal_component(const std::vector<Eigen::Vector3f>& normals, int axis) {
  std::vector<float> values(normals.size());
  std::transform(normals.begin(), normals.end(), values.begin(),
                 [axis](const Eigen::Vector3f& n) { return n[axis]; });
  return values;
}

}  // namespace

io::ExrImage pass_image(const Passes& passes) {
  const Frame& frame = passes.frame;
  io::ExrImage image;
  image.width = frame.width;
  image.height = frame.height;
  image.channels.push_back({"depth", frame.depth});
  image.channels.push_back({"normal.X", normal_component(frame.normal, 0)});
  image.channels.push_back({"normal.Y", normal_component(frame.normal, 1)});
  image.channels.push_back({"normal.Z", normal_component(frame.normal, 2)});
  image.channels.push_back({"part", to_float(passes.part)});
  image.channels.push_back({"vertex", to_float(passes.vertex)});
  image.channels.push_back({"object", to_float(frame.object)});
  return image;
}

void write_pass_file(const std::filesystem::path& path, const Passes& passes) {
  io::write_exr(path, pass_image(passes));
}

std::vector<ChannelStatistics> channel_statistics(const io::ExrImage& image) {
  std::vector<ChannelStatistics> all;
  for (const io::ExrChannel& channel : image.channels) {
    ChannelStatistics s;
    s.name = channel.name;
    s.stored = channel.stored;
    double sum = 0.0;
    for (float value : channel.values) {
      if (std::isnan(value)) {
        ++s.nan;
      } else if (std::isinf(value)) {
        ++s.infinite;
      } else {
        s.min = s.finite == 0 ? value : std::min<double>(s.min, value);
        s.max = s.finite == 0 ? value : std::max<double>(s.max, value);
        sum += value;
        ++s.finite;
      }
    }
    s.mean = s.finite > 0 ? sum / double(s.finite) : 0.0;
    all.push_back(s);
  }
  return all;
}

}  // namespace smplsynth::render
