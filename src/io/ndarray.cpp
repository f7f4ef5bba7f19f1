#include "smplsynth/io/ndarray.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/utf8.hpp"

namespace smplsynth::io {

static_assert(std::endian::native == std::endian::little,
              "smplsynth reads little-endian files into memory as they are");

std::size_t item_size(DType dtype) {
  switch (dtype) {
    case DType::kBool:
    case DType::kUInt8:
      return 1;
    case DType::kInt32:
    case DType::kUInt32:
    case DType::kFloat32:
    case DType::kUnicode:
      return 4;
    case DType::kInt64:
    case DType::kUInt64:
    case DType::kFloat64:
      return 8;
  }
  return 0;
}

std::optional<DType> dtype_from_code(char kind, std::size_t size) {
  switch (kind) {
    case 'b':
      return size == 1 ? std::optional(DType::kBool) : std::nullopt;
    case 'u':
      if (size == 1) return DType::kUInt8;
      if (size == 4) return DType::kUInt32;
      if (size == 8) return DType::kUInt64;
      return std::nullopt;
    case 'i':
      if (size == 4) return DType::kInt32;
      if (size == 8) return DType::kInt64;
      return std::nullopt;
    case 'f':
      if (size == 4) return DType::kFloat32;
      if (size == 8) return DType::kFloat64;
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

std::string numpy_descr(DType dtype, std::size_t text_width) {
  if (dtype == DType::kUnicode) return "<U" + std::to_string(text_width);
  const std::size_t size = item_size(dtype);
  const char order = size == 1 ? '|' : '<';
  char kind = 'f';
  if (dtype == DType::kBool) kind = 'b';
  if (dtype == DType::kUInt8 || dtype == DType::kUInt32 || dtype == DType::kUInt64) kind = 'u';
  if (dtype == DType::kInt32 || dtype == DType::kInt64) kind = 'i';
  return std::string{order, kind} + std::to_string(size);
}

std::optional<std::uint64_t> byte_count(DType dtype, std::span<const std::int64_t> shape,
                                        std::size_t text_width) {
  std::uint64_t elements = dtype == DType::kUnicode ? text_width : 1;
  if (elements == 0) return 0;
  bool empty = false;
  for (const std::int64_t extent : shape) {
    if (extent < 0) return std::nullopt;
    if (extent == 0) {
      empty = true;
      continue;
    }
    if (elements > kMaxElements / static_cast<std::uint64_t>(extent)) return std::nullopt;
    elements *= static_cast<std::uint64_t>(extent);
  }
  return empty ? 0 : elements * item_size(dtype);
}

std::string shape_string(std::span<const std::int64_t> shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ",";
    text += std::to_string(shape[i]);
  }
  if (shape.size() == 1) text += ",";
  return text + ")";
}

std::int64_t NdArray::element_count() const {
  std::int64_t count = 1;
  for (const std::int64_t extent : shape)
    count *= extent;
  return count;
}

std::string NdArray::shape_string() const {
  return io::shape_string(shape);
}

std::size_t NdArray::element_size() const {
  return item_size(dtype) * (dtype == DType::kUnicode ? text_width : 1);
}

namespace {

template <class Source>
Source load_element(const std::byte* bytes) {
  Source value;
  std::memcpy(&value, bytes, sizeof(Source));
  return value;
}

// Converts one element, refusing values the target cannot hold exactly.
template <class T, class Source>
T convert_element(Source value, std::string_view where) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(value);
  } else if constexpr (std::is_floating_point_v<Source>) {
    // T's range is [−2^k, 2^k): both bounds are exact in Source, the upper one exclusive.
    constexpr Source kLow = static_cast<Source>(std::numeric_limits<T>::min());
    if (!(value == std::floor(value)) || value < kLow || value >= -kLow)
      fail(where, "expected integer values, got " + std::to_string(value));
    return static_cast<T>(value);
  } else {
    if (!std::in_range<T>(value))
      fail(where, "integer " + std::to_string(value) + " does not fit " +
                      std::string(sizeof(T) == 4 ? "int32" : "int64"));
    return static_cast<T>(value);
  }
}

template <class T, class Source>
void convert_all(const NdArray& array, std::vector<T>& out, std::string_view where) {
  const std::int64_t count = array.element_count();
  const std::byte* bytes = array.data.data();
  const std::size_t dims = array.shape.size();
  if (!array.fortran_order || dims <= 1) {
    for (std::int64_t i = 0; i < count; ++i)
      out[i] = convert_element<T>(load_element<Source>(bytes + i * sizeof(Source)), where);
    return;
  }
  // Fortran storage: walk the storage in order, scattering each element to its C-order index.
  std::vector<std::int64_t> c_stride(dims, 1);
  for (std::size_t d = dims - 1; d-- > 0;)
    c_stride[d] = c_stride[d + 1] * array.shape[d + 1];
  std::vector<std::int64_t> index(dims, 0);
  for (std::int64_t i = 0; i < count; ++i) {
    std::int64_t c_index = 0;
    for (std::size_t d = 0; d < dims; ++d)
      c_index += index[d] * c_stride[d];
    out[c_index] = convert_element<T>(load_element<Source>(bytes + i * sizeof(Source)), where);
    for (std::size_t d = 0; d < dims && ++index[d] == array.shape[d]; ++d)
      index[d] = 0;
  }
}

}  // namespace

template <class T>
std::vector<T> to_c_order(const NdArray& array, std::string_view where) {
  const std::int64_t count = array.element_count();
  if (array.dtype == DType::kUnicode) fail(where, "expected numbers, got a text array");
  SMPLSYNTH_CHECK(array.data.size() == static_cast<std::size_t>(count) * array.element_size());
  std::vector<T> out(static_cast<std::size_t>(count));
  switch (array.dtype) {
    case DType::kBool:
    case DType::kUInt8:
      convert_all<T, std::uint8_t>(array, out, where);
      break;
    case DType::kInt32:
      convert_all<T, std::int32_t>(array, out, where);
      break;
    case DType::kInt64:
      convert_all<T, std::int64_t>(array, out, where);
      break;
    case DType::kUInt32:
      convert_all<T, std::uint32_t>(array, out, where);
      break;
    case DType::kUInt64:
      convert_all<T, std::uint64_t>(array, out, where);
      break;
    case DType::kFloat32:
      convert_all<T, float>(array, out, where);
      break;
    case DType::kFloat64:
      convert_all<T, double>(array, out, where);
      break;
    case DType::kUnicode:  // refused above
      break;
  }
  return out;
}

template std::vector<float> to_c_order<float>(const NdArray&, std::string_view);
template std::vector<double> to_c_order<double>(const NdArray&, std::string_view);
template std::vector<std::int64_t> to_c_order<std::int64_t>(const NdArray&, std::string_view);
template std::vector<std::int32_t> to_c_order<std::int32_t>(const NdArray&, std::string_view);

std::vector<std::string> to_strings(const NdArray& array, std::string_view where) {
  if (array.dtype != DType::kUnicode || array.shape.size() != 1)
    fail(where, "expected a 1-d text array, got " + std::string(to_string(array.dtype)) + " " +
                    array.shape_string());
  std::vector<std::string> out(static_cast<std::size_t>(array.shape[0]));
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t k = 0; k < array.text_width; ++k) {
      std::uint32_t code = 0;
      std::memcpy(&code, array.data.data() + (i * array.text_width + k) * 4, 4);
      if (code == 0) break;
      if (code > 0x10FFFF || (code >= 0xD800 && code < 0xE000))
        fail(where, "text element " + std::to_string(i) + " holds an invalid code point");
      append_utf8(out[i], code);
    }
  }
  return out;
}

NdArray make_text_array(std::span<const std::string> values) {
  std::vector<std::vector<std::uint32_t>> points;
  std::size_t width = 1;
  for (const std::string& value : values) {
    auto decoded = decode_utf8(value);
    SMPLSYNTH_CHECK(decoded.has_value());  // names made by the program are UTF-8
    points.push_back(std::move(*decoded));
    width = std::max(width, points.back().size());
  }
  NdArray array{.dtype = DType::kUnicode,
                .shape = {static_cast<std::int64_t>(values.size())},
                .text_width = width};
  array.data.resize(values.size() * width * 4);
  for (std::size_t i = 0; i < points.size(); ++i)
    std::memcpy(array.data.data() + i * width * 4, points[i].data(), points[i].size() * 4);
  return array;
}

namespace {
template <class T>
constexpr DType dtype_of() {
  if constexpr (std::is_same_v<T, float>) return DType::kFloat32;
  if constexpr (std::is_same_v<T, double>) return DType::kFloat64;
  if constexpr (std::is_same_v<T, std::int32_t>) return DType::kInt32;
  if constexpr (std::is_same_v<T, std::int64_t>) return DType::kInt64;
  if constexpr (std::is_same_v<T, std::uint32_t>) return DType::kUInt32;
  if constexpr (std::is_same_v<T, std::uint8_t>) return DType::kUInt8;
}
}  // namespace

template <class T>
NdArray make_ndarray(std::span<const T> values, std::vector<std::int64_t> shape) {
  NdArray array;
  array.dtype = dtype_of<T>();
  array.shape = std::move(shape);
  SMPLSYNTH_CHECK(array.element_count() == static_cast<std::int64_t>(values.size()));
  array.data.resize(values.size_bytes());
  if (!values.empty()) std::memcpy(array.data.data(), values.data(), values.size_bytes());
  return array;
}

template NdArray make_ndarray<float>(std::span<const float>, std::vector<std::int64_t>);
template NdArray make_ndarray<double>(std::span<const double>, std::vector<std::int64_t>);
template NdArray make_ndarray<std::int32_t>(std::span<const std::int32_t>,
                                            std::vector<std::int64_t>);
template NdArray make_ndarray<std::int64_t>(std::span<const std::int64_t>,
                                            std::vector<std::int64_t>);
template NdArray make_ndarray<std::uint32_t>(std::span<const std::uint32_t>,
                                             std::vector<std::int64_t>);
template NdArray make_ndarray<std::uint8_t>(std::span<const std::uint8_t>,
                                            std::vector<std::int64_t>);

}  // namespace smplsynth::io
