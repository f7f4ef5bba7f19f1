// libFuzzer target: the PyTorch checkpoint reader behind `smplsynth transfer --weights` and
// `check` (read_torch_checkpoint_bytes, either format: the restricted unpickler, libzip in
// memory, the storages), then npt_weights_from_state_dict, as load_npt_weights does.
//
// Contract under test (torch_checkpoint.hpp, npt_weights.hpp): any input either reads or throws
// smplsynth::Error; nothing else may escape (std::bad_alloc would mean a size taken on trust).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/io/torch_checkpoint.hpp"
#include "smplsynth/transfer/npt_weights.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const smplsynth::io::StateDict dict =
        smplsynth::io::read_torch_checkpoint_bytes(bytes, "fuzz.pt");
    for (const smplsynth::io::NamedTensor& tensor : dict.tensors)
      if (tensor.array.element_count() < 0) std::abort();
    (void)smplsynth::transfer::npt_weights_from_state_dict(dict, "fuzz.pt");
  } catch (const smplsynth::Error&) {
  }
  return 0;
}
