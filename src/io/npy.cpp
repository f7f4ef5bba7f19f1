#include "smplsynth/io/npy.hpp"

#include <cctype>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "smplsynth/core/error.hpp"

namespace smplsynth::io {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";
constexpr std::size_t kMaxHeaderBytes = 1 << 20;

// The header is a Python dict literal, e.g.
//   {'descr': '<f4', 'fortran_order': False, 'shape': (6890, 3), }
// This reader accepts exactly the subset numpy writes: string keys; values that are strings,
// True/False, or tuples of non-negative integers.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, std::string_view where) : text_(text), where_(where) {}

  void parse(std::string& descr, bool& fortran_order, std::vector<std::int64_t>& shape) {
    bool seen_descr = false, seen_order = false, seen_shape = false;
    expect('{');
    while (!consume('}')) {
      const std::string key = parse_string();
      expect(':');
      if (key == "descr") {
        descr = parse_string();
        seen_descr = true;
      } else if (key == "fortran_order") {
        fortran_order = parse_bool();
        seen_order = true;
      } else if (key == "shape") {
        shape = parse_shape();
        seen_shape = true;
      } else {
        error("unexpected header key '" + key + "'");
      }
      if (!consume(',')) {
        expect('}');
        break;
      }
    }
    if (!seen_descr || !seen_order || !seen_shape)
      error("header must have 'descr', 'fortran_order' and 'shape'");
  }

 private:
  [[noreturn]] void error(const std::string& message) const {
    fail(where_, "bad .npy header: " + message);
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
  }
  bool consume(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!consume(c)) error(std::string("expected '") + c + "' at offset " + std::to_string(pos_));
  }
  std::string parse_string() {
    skip_space();
    if (pos_ >= text_.size() || (text_[pos_] != '\'' && text_[pos_] != '"'))
      error("expected a quoted string at offset " + std::to_string(pos_));
    const char quote = text_[pos_++];
    const std::size_t end = text_.find(quote, pos_);
    if (end == std::string_view::npos) error("unterminated string");
    std::string value(text_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return value;
  }
  bool parse_bool() {
    skip_space();
    for (const auto& [word, value] : {std::pair{"True", true}, std::pair{"False", false}}) {
      const std::size_t length = std::strlen(word);
      if (text_.substr(pos_, length) == word) {
        pos_ += length;
        return value;
      }
    }
    error("fortran_order must be True or False");
  }
  std::vector<std::int64_t> parse_shape() {
    std::vector<std::int64_t> shape;
    expect('(');
    while (!consume(')')) {
      skip_space();
      std::int64_t extent = 0;
      std::size_t digits = 0;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        if (extent > (std::numeric_limits<std::int64_t>::max() - 9) / 10) error("shape too large");
        extent = extent * 10 + (text_[pos_++] - '0');
        ++digits;
      }
      if (digits == 0) error("shape must be a tuple of non-negative integers");
      shape.push_back(extent);
      if (!consume(',')) {
        expect(')');
        break;
      }
    }
    return shape;
  }

  std::string_view text_;
  std::string_view where_;
  std::size_t pos_ = 0;
};

// The dtype, and for text ('<U<n>') its width in code points.
std::pair<DType, std::size_t> parse_descr(const std::string& descr, std::string_view where) {
  const auto refuse = [&](const std::string& why) -> std::pair<DType, std::size_t> {
    fail(where, "unsupported dtype '" + descr + "' (" + why +
                    "); expected little-endian bool, uint8, int32, int64, uint32, uint64, "
                    "float32, float64 or str ('<U')");
  };
  if (descr.size() >= 2 && descr[1] == 'O') refuse("object arrays need pickle");
  if (descr.size() < 3) refuse("not a simple numeric type");
  const char order = descr[0];
  const char kind = descr[1];
  if (order == '>') refuse("big-endian");
  if (order != '<' && order != '|' && order != '=') refuse("unknown byte order");
  std::size_t size = 0;
  for (std::size_t i = 2; i < descr.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(descr[i])) || size > 64)
      refuse("not a simple numeric type");
    size = size * 10 + static_cast<std::size_t>(descr[i] - '0');
  }
  if (kind == 'U') {
    if (order == '|') refuse("no byte order given for text");
    return {DType::kUnicode, size};
  }
  const std::optional<DType> dtype = dtype_from_code(kind, size);
  if (!dtype) refuse("unsupported kind or size");
  if (order == '|' && size != 1) refuse("no byte order given for a multi-byte type");
  return {*dtype, 0};
}

std::uint32_t read_le(std::span<const std::byte> bytes, std::size_t offset, std::size_t width) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < width; ++i)
    value |= static_cast<std::uint32_t>(bytes[offset + i]) << (8 * i);
  return value;
}

}  // namespace

NdArray parse_npy(std::span<const std::byte> bytes, std::string_view where) {
  // 1. Magic string and version: "\x93NUMPY", major, minor.
  if (bytes.size() < kMagic.size() + 2 ||
      std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0)
    fail(where, "not a .npy array (bad magic; expected \\x93NUMPY)");
  const int major = static_cast<int>(bytes[6]);
  if (major < 1 || major > 3)
    fail(where, "unsupported .npy version " + std::to_string(major) + " (expected 1, 2 or 3)");

  // 2. Header length: 2 bytes in version 1, 4 bytes in versions 2 and 3.
  const std::size_t length_width = major == 1 ? 2 : 4;
  const std::size_t header_start = 8 + length_width;
  if (bytes.size() < header_start) fail(where, "truncated .npy header");
  const std::size_t header_length = read_le(bytes, 8, length_width);
  if (header_length > kMaxHeaderBytes || header_start + header_length > bytes.size())
    fail(where, "truncated .npy header (declares " + std::to_string(header_length) + " bytes)");
  const std::string_view header(reinterpret_cast<const char*>(bytes.data()) + header_start,
                                header_length);

  // 3. The header dict.
  std::string descr;
  NdArray array;
  HeaderParser(header, where).parse(descr, array.fortran_order, array.shape);
  std::tie(array.dtype, array.text_width) = parse_descr(descr, where);
  if (array.shape.size() > kMaxNpyDimensions)
    fail(where, "expected at most " + std::to_string(kMaxNpyDimensions) + " dimensions, got " +
                    array.shape_string());

  // 4. The body: exactly element count × item size bytes.
  const std::optional<std::uint64_t> expected =
      byte_count(array.dtype, array.shape, array.text_width);
  if (!expected) fail(where, "array too large: shape " + array.shape_string());
  const std::size_t body = bytes.size() - header_start - header_length;
  if (body != *expected)
    fail(where, "array data has " + std::to_string(body) + " bytes, expected " +
                    std::to_string(*expected) + " for " + std::string(to_string(array.dtype)) +
                    " " + array.shape_string());
  const auto* first = bytes.data() + header_start + header_length;
  array.data.assign(first, first + body);
  return array;
}

std::vector<std::byte> npy_header(DType dtype, std::span<const std::int64_t> shape,
                                  bool fortran_order, std::size_t text_width) {
  std::string header = "{'descr': '" + numpy_descr(dtype, text_width) +
                       "', 'fortran_order': " + (fortran_order ? "True" : "False") +
                       ", 'shape': " + shape_string(shape) + ", }";
  // numpy pads with spaces so that the data starts on a 64-byte boundary, ending in '\n'.
  const std::size_t unpadded = kMagic.size() + 4 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  SMPLSYNTH_CHECK(header.size() <= 0xFFFF);

  std::vector<std::byte> out;
  out.reserve(kMagic.size() + 4 + header.size());
  for (const char c : kMagic)
    out.push_back(static_cast<std::byte>(c));
  out.push_back(std::byte{1});
  out.push_back(std::byte{0});
  out.push_back(static_cast<std::byte>(header.size() & 0xFF));
  out.push_back(static_cast<std::byte>(header.size() >> 8));
  for (const char c : header)
    out.push_back(static_cast<std::byte>(c));
  return out;
}

std::vector<std::byte> serialize_npy(const NdArray& array) {
  std::vector<std::byte> out =
      npy_header(array.dtype, array.shape, array.fortran_order, array.text_width);
  out.insert(out.end(), array.data.begin(), array.data.end());
  return out;
}

}  // namespace smplsynth::io
