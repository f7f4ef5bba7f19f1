// A typed n-dimensional buffer as it crosses a file boundary (npy, npz, pickle).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smplsynth::io {

// The element types smplsynth reads and writes; all little-endian.
enum class DType { kBool, kUInt8, kInt32, kInt64, kUInt32, kUInt64, kFloat32, kFloat64 };

// numpy's name for the type: "float32", "uint32", "bool", ...
std::string_view to_string(DType dtype);
std::size_t item_size(DType dtype);
// From numpy's type code: kind 'f' | 'i' | 'u' | 'b' and the size in bytes ("<f4" → 'f', 4).
std::optional<DType> dtype_from_code(char kind, std::size_t size);
// numpy's type string for little-endian storage: "<f4", "|u1", "|b1", ...
std::string numpy_descr(DType dtype);

// An array's bytes with their dtype, shape and memory order made explicit.
struct NdArray {
  DType dtype = DType::kFloat32;
  std::vector<std::int64_t> shape{};  // empty for a 0-d array (one element)
  bool fortran_order = false;         // column-major storage when true
  std::vector<std::byte> data{};      // element_count() × item_size(dtype) bytes, little-endian

  std::int64_t element_count() const;
  // "(6890,3,207)", "(24,)", "()": numpy's spelling, used in error messages.
  std::string shape_string() const;
};

// The most elements an array may have: 2^40, far beyond any model, and small enough that sizes
// never overflow.
inline constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 40;

// Bytes of an array of this dtype and shape; nullopt when any extent is negative or the nonzero
// extents multiply past kMaxElements (even if another extent is 0).
std::optional<std::uint64_t> byte_count(DType dtype, std::span<const std::int64_t> shape);

// Formats a shape the way NdArray::shape_string does.
std::string shape_string(std::span<const std::int64_t> shape);

// The elements converted to T in C (row-major) order, whatever the storage order.
// T is float, double, std::int64_t or std::int32_t. Integers that do not fit T, and
// non-integral conversions to an integer T (floats to int), throw Error naming `where`.
template <class T>
std::vector<T> to_c_order(const NdArray& array, std::string_view where);

// A C-order array holding `values` (float, double, std::int32_t, std::int64_t, std::uint32_t,
// std::uint8_t); values.size() must equal the product of shape.
template <class T>
NdArray make_ndarray(std::span<const T> values, std::vector<std::int64_t> shape);

}  // namespace smplsynth::io
