#include "smplsynth/io/exr_file.hpp"

#include <ImathBox.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <exception>
#include <set>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::io {
namespace {

// The one place where OpenEXR's exceptions (Iex::BaseExc, std::exception) become Errors that name
// the file; our own Errors pass unchanged.
template <class Work>
auto with_exr_errors(const std::filesystem::path& path, Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path.string(), std::string("OpenEXR: ") + e.what());
  }
}

ExrPixelType from_imf(Imf::PixelType type) {
  switch (type) {
    case Imf::UINT:
      return ExrPixelType::kUint;
    case Imf::HALF:
      return ExrPixelType::kHalf;
    default:
      return ExrPixelType::kFloat;
  }
}

bool side_ok(long long side) {
  return side >= 1 && side <= kMaxExrSide;
}

void check_image(const std::filesystem::path& path, const ExrImage& image) {
  const std::string where = path.string();
  if (!side_ok(image.width) || !side_ok(image.height))
    fail(where, "image size: expected sides in [1, " + std::to_string(kMaxExrSide) + "], got " +
                    std::to_string(image.width) + "x" + std::to_string(image.height));
  const std::size_t pixels = std::size_t(image.width) * std::size_t(image.height);
  std::set<std::string> names;
  for (const ExrChannel& channel : image.channels) {
    if (channel.name.empty()) fail(where, "channel names must not be empty");
    if (!names.insert(channel.name).second)
      fail(where, "channel '" + channel.name + "' is listed twice");
    if (channel.values.size() != pixels)
      fail(where, "channel '" + channel.name + "': expected " + std::to_string(pixels) +
                      " values (H×W), got " + std::to_string(channel.values.size()));
  }
}

// A slice over `values`, an H×W row-major float buffer whose first pixel is the corner of
// `window` (OpenEXR addresses pixels by absolute coordinates; Slice::Make offsets the base).
Imf::Slice float_slice(const std::vector<float>& values, const Imath::Box2i& window, int width) {
  return Imf::Slice::Make(Imf::FLOAT, values.data(), window, sizeof(float),
                          std::size_t(width) * sizeof(float));
}

}  // namespace

const ExrChannel* ExrImage::find(std::string_view name) const {
  for (const ExrChannel& channel : channels)
    if (channel.name == name) return &channel;
  return nullptr;
}

void write_exr(const std::filesystem::path& path, const ExrImage& image) {
  check_image(path, image);
  write_then_publish(path, [&](const std::filesystem::path& partial) {
    with_exr_errors(path, [&] {
      Imf::Header header(image.width, image.height);
      header.compression() = Imf::ZIP_COMPRESSION;
      Imf::FrameBuffer frame_buffer;
      for (const ExrChannel& channel : image.channels) {
        header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
        frame_buffer.insert(channel.name,
                            float_slice(channel.values, header.dataWindow(), image.width));
      }
      Imf::OutputFile file(partial.c_str(), header);
      file.setFrameBuffer(frame_buffer);
      file.writePixels(image.height);
    });
  });
}

ExrImage read_exr(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) fail(where, "no such file");
  return with_exr_errors(path, [&] {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const long long width = (long long)window.max.x - window.min.x + 1;
    const long long height = (long long)window.max.y - window.min.y + 1;
    if (!side_ok(width) || !side_ok(height))
      fail(where, "data window: expected sides in [1, " + std::to_string(kMaxExrSide) + "], got " +
                      std::to_string(width) + "x" + std::to_string(height));
    const Imf::ChannelList& list = file.header().channels();
    int count = 0;
    for (auto it = list.begin(); it != list.end(); ++it)
      ++count;
    if (count > kMaxExrChannels)
      fail(where, "expected at most " + std::to_string(kMaxExrChannels) + " channels, got " +
                      std::to_string(count));
    // A header alone can claim any size: refuse before allocating what it claims.
    if (width * height * count > kMaxExrValues)
      fail(where, std::to_string(width) + "x" + std::to_string(height) + " pixels of " +
                      std::to_string(count) + " channels: expected at most " +
                      std::to_string(kMaxExrValues) + " values in all");

    ExrImage image;
    image.width = int(width);
    image.height = int(height);
    image.channels.reserve(std::size_t(count));
    Imf::FrameBuffer frame_buffer;
    for (auto it = list.begin(); it != list.end(); ++it) {
      if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
        fail(where, std::string("channel '") + it.name() + "' is subsampled; expected full size");
      ExrChannel& channel = image.channels.emplace_back();
      channel.name = it.name();
      channel.stored = from_imf(it.channel().type);
      channel.values.assign(std::size_t(width) * std::size_t(height), 0.0f);
      frame_buffer.insert(it.name(), float_slice(channel.values, window, image.width));
    }
    file.setFrameBuffer(frame_buffer);
    file.readPixels(window.min.y, window.max.y);
    return image;
  });
}

}  // namespace smplsynth::io
