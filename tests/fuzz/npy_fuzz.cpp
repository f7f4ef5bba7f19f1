// libFuzzer target: parse_npy on arbitrary bytes.
//
// Contract under test (npy.hpp): any input either parses or throws smplsynth::Error; nothing else
// may escape (another exception, a sanitizer report or an abort is a bug). A parsed array must
// also survive to_c_order and a serialize_npy → parse_npy round trip unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/io/npy.hpp"

namespace {

void check_round_trip(const smplsynth::io::NdArray& array) {
  using namespace smplsynth::io;
  const NdArray back = parse_npy(serialize_npy(array), "round trip");
  if (back.dtype != array.dtype || back.shape != array.shape ||
      back.fortran_order != array.fortran_order || back.data != array.data)
    std::abort();  // serialize_npy wrote something parse_npy reads differently
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const smplsynth::io::NdArray array = smplsynth::io::parse_npy(bytes, "fuzz.npy");
    check_round_trip(array);
    if (array.element_count() < 0) std::abort();
    (void)smplsynth::io::to_c_order<double>(array, "fuzz.npy");
    (void)smplsynth::io::to_c_order<std::int64_t>(array, "fuzz.npy");  // may refuse: an Error
  } catch (const smplsynth::Error&) {
    // Refusing bad input is the expected outcome for most inputs.
  }
  return 0;
}
