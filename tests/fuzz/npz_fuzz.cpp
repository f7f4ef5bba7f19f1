// libFuzzer target: read_npz_bytes (libzip in memory, then parse_npy on each member).
//
// Contract under test (npz.hpp): any input either reads or throws smplsynth::Error; nothing else
// may escape. Each array read must convert to C order without tripping a sanitizer.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/io/npz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const smplsynth::io::NpzArrays arrays = smplsynth::io::read_npz_bytes(bytes, "fuzz.npz");
    for (const auto& [key, array] : arrays) {
      if (array.element_count() < 0) std::abort();
      (void)smplsynth::io::to_c_order<float>(array, key);
    }
  } catch (const smplsynth::Error&) {
  }
  return 0;
}
