// The .npy format (numpy's NEP 1), versions 1.0, 2.0 and 3.0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "smplsynth/io/ndarray.hpp"

namespace smplsynth::io {

// The most dimensions a .npy array may have here; SMPL files use 0-d to 3-d arrays.
inline constexpr std::size_t kMaxNpyDimensions = 3;

// Parses one .npy file held in `bytes`. Accepts little-endian (or byte-order-free) bool, uint8,
// int32, int64, uint32, uint64, float32 and float64 arrays in C or Fortran order, 0-d to 3-d.
// Anything else (big-endian, object or structured dtypes, pickled data, a truncated or oversized
// body, a malformed header) throws Error("<where>: <what was expected>").
NdArray parse_npy(std::span<const std::byte> bytes, std::string_view where);

// The .npy header alone (magic, version 1.0, the dict padded to 64 bytes as numpy writes it) of an
// array of `dtype` and `shape`: what precedes the data, for writers that append the data in parts.
std::vector<std::byte> npy_header(DType dtype, std::span<const std::int64_t> shape,
                                  bool fortran_order = false, std::size_t text_width = 1);

// The .npy bytes of `array` (version 1.0 header, padded to 64 bytes as numpy writes it).
std::vector<std::byte> serialize_npy(const NdArray& array);

}  // namespace smplsynth::io
