// A typed n-dimensional buffer as it crosses a file boundary (npy, npz, pickle).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::io {

// The element types smplsynth reads and writes; all little-endian. kUnicode is numpy's '<U<n>':
// fixed-width text of NdArray::text_width UTF-32 code points per element (names, labels).
enum class DType { kBool, kUInt8, kInt32, kInt64, kUInt32, kUInt64, kFloat32, kFloat64, kUnicode };

// numpy's name for the type: "float32", "uint32", "bool", ...
inline constexpr std::array<NamedValue<DType>, 9> kDTypeNames{{{DType::kBool, "bool"},
                                                               {DType::kUInt8, "uint8"},
                                                               {DType::kInt32, "int32"},
                                                               {DType::kInt64, "int64"},
                                                               {DType::kUInt32, "uint32"},
                                                               {DType::kUInt64, "uint64"},
                                                               {DType::kFloat32, "float32"},
                                                               {DType::kFloat64, "float64"},
                                                               {DType::kUnicode, "str"}}};
inline std::string_view to_string(DType dtype) {
  return name_of(kDTypeNames, dtype);
}
// Bytes per element; for kUnicode, per code point (4).
std::size_t item_size(DType dtype);
// From numpy's type code: kind 'f' | 'i' | 'u' | 'b' and the size in bytes ("<f4" → 'f', 4).
std::optional<DType> dtype_from_code(char kind, std::size_t size);
// numpy's type string for little-endian storage: "<f4", "|u1", "|b1", "<U12" (text_width 12), ...
std::string numpy_descr(DType dtype, std::size_t text_width = 1);

// An array's bytes with their dtype, shape and memory order made explicit.
struct NdArray {
  DType dtype = DType::kFloat32;
  std::vector<std::int64_t> shape{};  // empty for a 0-d array (one element)
  bool fortran_order = false;         // column-major storage when true
  std::vector<std::byte> data{};      // element_count() × element_size() bytes, little-endian
  std::size_t text_width = 0;         // kUnicode: code points per element (NUL-padded)

  std::int64_t element_count() const;
  std::size_t element_size() const;  // item_size(dtype), × text_width for kUnicode
  // "(6890,3,207)", "(24,)", "()": numpy's spelling, used in error messages.
  std::string shape_string() const;
};

// The most elements an array may have: 2^40, far beyond any model, and small enough that sizes
// never overflow.
inline constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 40;

// Bytes of an array of this dtype and shape; nullopt when any extent is negative or the nonzero
// extents multiply past kMaxElements (even if another extent is 0).
std::optional<std::uint64_t> byte_count(DType dtype, std::span<const std::int64_t> shape,
                                        std::size_t text_width = 1);

// Formats a shape the way NdArray::shape_string does.
std::string shape_string(std::span<const std::int64_t> shape);

// The elements converted to T in C (row-major) order, whatever the storage order.
// T is float, double, std::int64_t or std::int32_t. Integers that do not fit T, non-integral
// conversions to an integer T (floats to int) and text arrays throw Error naming `where`.
template <class T>
std::vector<T> to_c_order(const NdArray& array, std::string_view where);

// The elements of a 1-d kUnicode array as UTF-8 strings (trailing NULs dropped). Error naming
// `where` for any other array.
std::vector<std::string> to_strings(const NdArray& array, std::string_view where);

// A 1-d kUnicode array of UTF-8 `values`, as wide as the longest.
NdArray make_text_array(std::span<const std::string> values);

// A C-order array holding `values` (float, double, std::int32_t, std::int64_t, std::uint32_t,
// std::uint8_t); values.size() must equal the product of shape.
template <class T>
NdArray make_ndarray(std::span<const T> values, std::vector<std::int64_t> shape);

}  // namespace smplsynth::io
