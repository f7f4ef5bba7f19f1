// Weights files for tests: any tensors (also wrong ones) written in the smplsynth HDF5 layout
// with io::hdf5 directly, so that the reader's checks can be exercised; and truncated copies.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "smplsynth/io/state_dict.hpp"
#include "smplsynth/transfer/npt_weights.hpp"

namespace smplsynth::testing {

// The widths of the small random NPT networks the transfer tests make (encoder, decoder).
inline const transfer::NptWidths kSmallWidths{{8, 16, 32}, {35, 17, 8}};

// Writes `dict` as docs/weights-format.md lays weights out (root attributes format,
// format_version, architecture; one dataset per key under /parameters), without any check of
// the tensors, and with the given attribute values.
void write_raw_hdf5_weights(const std::filesystem::path& path, const io::StateDict& dict,
                            std::string_view format = "smplsynth-npt-weights",
                            std::int64_t format_version = 1, std::string_view architecture = "npt");

// The first `keep` bytes of `from`, as `to` (a file cut short by a failed copy or download).
void write_truncated_copy(const std::filesystem::path& from, const std::filesystem::path& to,
                          std::size_t keep);

}  // namespace smplsynth::testing
