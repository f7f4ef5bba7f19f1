// PyTorch checkpoints written by `torch.save(model.state_dict(), f)`, read without Python.
//
// Two container formats exist (torch/serialization.py):
//   legacy (PyTorch < 1.6, and later with _use_new_zipfile_serialization=False): five pickles in a
//     row — the magic number 0x1950a86a20f9469cfc6c, the protocol version 1001, a dict of system
//     facts (little_endian, type sizes), the state_dict, and the sorted list of storage keys —
//     then, for each key in that order, an int64 element count and the storage's raw little-endian
//     bytes;
//   zip (PyTorch ≥ 1.6): an archive with `<name>/data.pkl` (the state_dict pickle) and one member
//     `<name>/data/<key>` of raw bytes per storage.
// In both, a tensor is `torch._utils._rebuild_tensor_v2(storage, offset, size, stride, ...)` whose
// storage is a persistent id `('storage', torch.FloatStorage, key, location, numel[, view])`.
//
// The pickles go through the restricted unpickler (pickle.hpp) with torch_pickle_policy(): nothing
// is executed, and any other global is refused with its name. Tensors may have any strides and a
// storage offset; they come out in C order. Errors name the file and the tensor's key.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string_view>

#include "smplsynth/core/named_values.hpp"
#include "smplsynth/io/pickle.hpp"
#include "smplsynth/io/state_dict.hpp"

namespace smplsynth::io {

enum class TorchFormat { kLegacy, kZip };
// "legacy (PyTorch < 1.6)" or "zip (PyTorch >= 1.6)".
inline constexpr std::array<NamedValue<TorchFormat>, 2> kTorchFormatNames{
    {{TorchFormat::kLegacy, "legacy (PyTorch < 1.6)"}, {TorchFormat::kZip, "zip (PyTorch >= 1.6)"}}};
inline std::string_view to_string(TorchFormat format) {
  return name_of(kTorchFormatNames, format);
}

// The format the first bytes of a file announce (8 are enough); nullopt for anything else.
std::optional<TorchFormat> detect_torch_format(std::span<const std::byte> head);

// The globals a state_dict pickle may name: collections.OrderedDict, torch._utils'
// _rebuild_tensor(_v2) and _rebuild_parameter, and the typed storage classes (torch.FloatStorage,
// torch.DoubleStorage, ...). Persistent ids are allowed (they name the storages).
UnpicklePolicy torch_pickle_policy();

// Reads a checkpoint in either format. Tensors of dtype float32, float64, int32, int64, uint8 and
// bool are returned as they are; half, bfloat16, int16 and int8 storages are refused. A root that
// is not a dict of tensors (a whole pickled module, a training checkpoint dict) is refused with a
// message saying what it holds.
StateDict read_torch_checkpoint(const std::filesystem::path& path);
// The same from bytes in memory; `where` names them in errors.
StateDict read_torch_checkpoint_bytes(std::span<const std::byte> bytes, std::string_view where);

}  // namespace smplsynth::io
