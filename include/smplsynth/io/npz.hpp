// numpy .npz archives: a zip of .npy members, stored or deflated.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "smplsynth/io/ndarray.hpp"

namespace smplsynth::io {

// Arrays by name (the member name without ".npy"), sorted by name.
using NpzArrays = std::map<std::string, NdArray>;

// Reads every member. Errors name the file and the member ("model.npz: posedirs.npy: ...").
NpzArrays read_npz(const std::filesystem::path& path);
// The same from bytes in memory; `where` names them in errors.
NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view where);

enum class NpzCompression { kStored, kDeflate };

// Writes `arrays` to `path` atomically: on failure nothing is left at `path`, and an existing
// file there is untouched. The bytes depend only on the arrays (fixed member timestamps).
void write_npz(const std::filesystem::path& path, const NpzArrays& arrays,
               NpzCompression compression = NpzCompression::kStored);

}  // namespace smplsynth::io
