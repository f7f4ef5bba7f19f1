// libFuzzer target: io::read_exr (OpenEXR), as `smplsynth render --check` reads a file.
//
// The reader takes a path, so the bytes go to a file of this process first. Contract under test
// (exr_file.hpp): any input either reads — every channel holding width × height values — or
// throws smplsynth::Error; nothing else (OpenEXR's own exceptions included) may escape.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/exr_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = "/tmp/smplsynth-exr-fuzz-" + std::to_string(::getpid()) + ".exr";
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const smplsynth::io::ExrImage image = smplsynth::io::read_exr(path);
    for (const auto& channel : image.channels)
      if (channel.values.size() != static_cast<std::size_t>(image.width) * image.height)
        std::abort();
  } catch (const smplsynth::Error&) {
  }
  return 0;
}
