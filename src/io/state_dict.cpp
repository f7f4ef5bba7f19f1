#include "smplsynth/io/state_dict.hpp"

namespace smplsynth::io {

const NdArray* StateDict::find(std::string_view key) const {
  for (const NamedTensor& tensor : tensors)
    if (tensor.key == key) return &tensor.array;
  return nullptr;
}

std::int64_t StateDict::element_count() const {
  std::int64_t count = 0;
  for (const NamedTensor& tensor : tensors)
    count += tensor.array.element_count();
  return count;
}

}  // namespace smplsynth::io
