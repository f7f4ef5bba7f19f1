// A network's named tensors — PyTorch's state_dict — as read from a checkpoint or weights file.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/io/ndarray.hpp"

namespace smplsynth::io {

struct NamedTensor {
  std::string key;  // PyTorch's parameter name, e.g. "encoder.conv1.weight"
  NdArray array;    // C order, the tensor's dtype and shape
};

struct StateDict {
  std::vector<NamedTensor> tensors;  // in the file's order; keys are unique

  // The tensor under `key`; nullptr when there is none.
  const NdArray* find(std::string_view key) const;
  // Σ elements over all tensors (PyTorch's parameter count when the dict holds only parameters).
  std::int64_t element_count() const;
};

}  // namespace smplsynth::io
