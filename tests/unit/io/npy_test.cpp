// Tests for smplsynth/io/npy.hpp. Inputs are written by hand from numpy's format spec (NEP 1,
// numpy/lib/format.py), never with serialize_npy, so reader and writer are checked separately:
//   "\x93NUMPY" major minor, header length (uint16 LE in 1.0, uint32 LE in 2.0/3.0),
//   a Python dict literal padded with spaces and '\n' to a multiple of 64 bytes, then the data.
#include "smplsynth/io/npy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

using smplsynth::testing::as_span;
using smplsynth::testing::throws_error_with;

constexpr std::string_view kNpyWhere = "arrays/thing.npy";

NdArray parse(const std::string& bytes) {
  return parse_npy(as_span(bytes), kNpyWhere);
}

// The little-endian bytes of `values` (the host is little-endian; ndarray.cpp asserts it).
template <class T>
std::string le_bytes(std::initializer_list<T> values) {
  std::string out(values.size() * sizeof(T), '\0');
  std::memcpy(out.data(), std::data(values), out.size());
  return out;
}

// A .npy file as the spec lays it out: preamble, dict padded to a multiple of 64, data.
std::string npy(int major, std::string dict, const std::string& data) {
  const std::size_t preamble = major == 1 ? 10 : 12;
  const std::size_t unpadded = preamble + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string out = "\x93NUMPY";
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  const std::size_t length = dict.size();
  out.push_back(static_cast<char>(length & 0xFF));
  out.push_back(static_cast<char>((length >> 8) & 0xFF));
  if (major != 1) {
    out.push_back(static_cast<char>((length >> 16) & 0xFF));
    out.push_back(static_cast<char>((length >> 24) & 0xFF));
  }
  return out + dict + data;
}

std::string dict(std::string_view descr, bool fortran, std::string_view shape) {
  return "{'descr': '" + std::string(descr) +
         "', 'fortran_order': " + (fortran ? "True" : "False") +
         ", 'shape': " + std::string(shape) + ", }";
}

// -- well-formed files ---------------------------------------------------------------------------

TEST(NpyParse, Version1BytesAsNumpyWritesThem) {
  // np.save(f, np.array([1, 2, 3], dtype='<i4')) with numpy 1.24, byte for byte.
  const std::string bytes = std::string("\x93NUMPY\x01\x00v\x00", 10) +
                            "{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }" +
                            std::string(60, ' ') + "\n" +
                            std::string("\x01\x00\x00\x00\x02\x00\x00\x00\x03\x00\x00\x00", 12);
  ASSERT_EQ(bytes.size(), 140u);
  const NdArray array = parse(bytes);
  EXPECT_EQ(array.dtype, DType::kInt32);
  EXPECT_EQ(array.shape, (std::vector<std::int64_t>{3}));
  EXPECT_FALSE(array.fortran_order);
  EXPECT_EQ(to_c_order<std::int32_t>(array, kNpyWhere), (std::vector<std::int32_t>{1, 2, 3}));
}

TEST(NpyParse, Versions2And3HaveFourByteHeaderLengths) {
  for (const char major : {'\x02', '\x03'}) {
    // np.lib.format.write_array(f, np.array([1, 2, 3], '<i4'), version=(major, 0))
    const std::string bytes =
        std::string("\x93NUMPY", 6) + major + std::string("\x00t\x00\x00\x00", 5) +
        "{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }" + std::string(58, ' ') + "\n" +
        std::string("\x01\x00\x00\x00\x02\x00\x00\x00\x03\x00\x00\x00", 12);
    const NdArray array = parse(bytes);
    EXPECT_EQ(array.dtype, DType::kInt32) << int(major);
    EXPECT_EQ(to_c_order<std::int64_t>(array, kNpyWhere), (std::vector<std::int64_t>{1, 2, 3}));
  }
  // Version 3.0 allows a UTF-8 header; spacing and key order are free.
  const NdArray array = parse(
      npy(3, "{ 'shape':(2,),'fortran_order':False,  'descr':'<f8' }", le_bytes({0.5, -2.0})));
  EXPECT_EQ(array.dtype, DType::kFloat64);
  EXPECT_EQ(to_c_order<double>(array, kNpyWhere), (std::vector<double>{0.5, -2.0}));
}

TEST(NpyParse, EverySupportedDtype) {
  struct Case {
    std::string descr;
    DType dtype;
    std::string data;
    std::vector<double> values;
  };
  const std::vector<Case> cases = {
      {"|b1", DType::kBool, std::string("\x01\x00\x01", 3), {1, 0, 1}},
      {"|u1", DType::kUInt8, std::string("\x00\x7f\xff", 3), {0, 127, 255}},
      {"<i4", DType::kInt32, le_bytes<std::int32_t>({-1, 0, 2147483647}), {-1, 0, 2147483647}},
      {"<i8", DType::kInt64, le_bytes<std::int64_t>({-5, 1ll << 40, 7}), {-5, 1099511627776.0, 7}},
      {"<u4", DType::kUInt32, le_bytes<std::uint32_t>({0, 1, 4294967295u}), {0, 1, 4294967295.0}},
      {"<u8",
       DType::kUInt64,
       le_bytes<std::uint64_t>({3, 1ull << 63, 9}),
       {3, 9223372036854775808.0, 9}},
      {"<f4", DType::kFloat32, le_bytes<float>({1.5f, -0.25f, 1e30f}), {1.5, -0.25, double(1e30f)}},
      {"<f8", DType::kFloat64, le_bytes<double>({1e-300, -3.0, 0.1}), {1e-300, -3.0, 0.1}},
      // Byte-order-free spellings numpy also accepts for these types.
      {"<u1", DType::kUInt8, std::string("\x05\x06\x07", 3), {5, 6, 7}},
      {"=f8", DType::kFloat64, le_bytes<double>({1, 2, 3}), {1, 2, 3}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.descr);
    const NdArray array = parse(npy(1, dict(c.descr, false, "(3,)"), c.data));
    EXPECT_EQ(array.dtype, c.dtype);
    EXPECT_EQ(array.data.size(), c.data.size());
    EXPECT_EQ(to_c_order<double>(array, kNpyWhere), c.values);
  }
}

TEST(NpyParse, ZeroToThreeDimensions) {
  const NdArray scalar = parse(npy(1, dict("<f8", false, "()"), le_bytes({2.5})));
  EXPECT_TRUE(scalar.shape.empty());
  EXPECT_EQ(scalar.element_count(), 1);
  EXPECT_EQ(scalar.shape_string(), "()");
  EXPECT_EQ(to_c_order<double>(scalar, kNpyWhere), (std::vector<double>{2.5}));

  const NdArray vector =
      parse(npy(1, dict("<i8", false, "(4,)"), le_bytes<std::int64_t>({4, 3, 2, 1})));
  EXPECT_EQ(vector.shape, (std::vector<std::int64_t>{4}));

  const NdArray matrix =
      parse(npy(1, dict("<f4", false, "(2, 3)"), le_bytes<float>({0, 1, 2, 3, 4, 5})));
  EXPECT_EQ(matrix.shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(matrix.shape_string(), "(2,3)");

  std::vector<std::int32_t> cube_values(24);
  for (int i = 0; i < 24; ++i)
    cube_values[i] = i;
  std::string cube_data(24 * 4, '\0');
  std::memcpy(cube_data.data(), cube_values.data(), cube_data.size());
  const NdArray cube = parse(npy(1, dict("<i4", false, "(2, 3, 4)"), cube_data));
  EXPECT_EQ(cube.shape, (std::vector<std::int64_t>{2, 3, 4}));
  EXPECT_EQ(to_c_order<std::int32_t>(cube, kNpyWhere), cube_values);
}

TEST(NpyParse, EmptyArrays) {
  const NdArray empty = parse(npy(1, dict("<f4", false, "(0,)"), ""));
  EXPECT_EQ(empty.element_count(), 0);
  EXPECT_TRUE(to_c_order<float>(empty, kNpyWhere).empty());
  const NdArray empty2 = parse(npy(1, dict("<f8", true, "(3, 0)"), ""));
  EXPECT_EQ(empty2.shape, (std::vector<std::int64_t>{3, 0}));
  EXPECT_TRUE(to_c_order<double>(empty2, kNpyWhere).empty());
}

TEST(NpyParse, TextArraysAreFixedWidthUtf32) {
  // np.array(["pelvis", "hé"]) is '<U6': six UTF-32LE code points per element, NUL-padded.
  std::string data;
  const auto put = [&](std::u32string_view text) {
    for (std::size_t k = 0; k < 6; ++k) {
      const char32_t code = k < text.size() ? text[k] : 0;
      for (int b = 0; b < 4; ++b)
        data.push_back(static_cast<char>((code >> (8 * b)) & 0xFF));
    }
  };
  put(U"pelvis");
  put(U"h\u00e9");
  const NdArray array = parse(npy(1, dict("<U6", false, "(2,)"), data));
  EXPECT_EQ(array.dtype, DType::kUnicode);
  EXPECT_EQ(array.text_width, 6u);
  EXPECT_EQ(to_strings(array, kNpyWhere), (std::vector<std::string>{"pelvis", "h\xc3\xa9"}));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<float>(array, kNpyWhere); }, {kNpyWhere, "text"}));
  // make_text_array → serialize → parse gives the same strings and the same bytes as numpy's.
  const std::vector<std::string> names = {"pelvis", "h\xc3\xa9"};
  const NdArray made = make_text_array(names);
  EXPECT_EQ(made.data, array.data);
  const NdArray back = parse(std::string(reinterpret_cast<const char*>(serialize_npy(made).data()),
                                         serialize_npy(made).size()));
  EXPECT_EQ(to_strings(back, kNpyWhere), names);
}

TEST(NpyParse, FortranOrderGivesCOrderValues) {
  // np.asfortranarray(np.arange(6, dtype='<f4').reshape(2, 3)): storage 0 3 1 4 2 5.
  const NdArray matrix =
      parse(npy(1, dict("<f4", true, "(2, 3)"), le_bytes<float>({0, 3, 1, 4, 2, 5})));
  EXPECT_TRUE(matrix.fortran_order);
  EXPECT_EQ(to_c_order<float>(matrix, kNpyWhere), (std::vector<float>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(to_c_order<std::int64_t>(matrix, kNpyWhere),
            (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));

  // 3-d: element (i, j, k) = 100 i + 10 j + k, stored with i fastest (Fortran).
  std::vector<double> fortran_storage;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i)
        fortran_storage.push_back(100 * i + 10 * j + k);
  std::string data(fortran_storage.size() * 8, '\0');
  std::memcpy(data.data(), fortran_storage.data(), data.size());
  const NdArray cube = parse(npy(1, dict("<f8", true, "(2, 3, 4)"), data));
  const std::vector<double> c_order = to_c_order<double>(cube, kNpyWhere);
  ASSERT_EQ(c_order.size(), 24u);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k)
        EXPECT_EQ(c_order[i * 12 + j * 4 + k], 100 * i + 10 * j + k);

  // 1-d and 0-d arrays are the same in either order.
  const NdArray vector =
      parse(npy(1, dict("<i4", true, "(3,)"), le_bytes<std::int32_t>({7, 8, 9})));
  EXPECT_EQ(to_c_order<std::int32_t>(vector, kNpyWhere), (std::vector<std::int32_t>{7, 8, 9}));
}

// -- serialize_npy
// ---------------------------------------------------------------------------------

TEST(NpySerialize, RoundTripsEveryDtypeAndOrder) {
  const std::vector<DType> dtypes = {DType::kBool,    DType::kUInt8,  DType::kInt32,
                                     DType::kInt64,   DType::kUInt32, DType::kUInt64,
                                     DType::kFloat32, DType::kFloat64};
  const std::vector<std::vector<std::int64_t>> shapes = {{}, {5}, {2, 3}, {2, 3, 4}, {0, 3}};
  for (const DType dtype : dtypes) {
    for (const auto& shape : shapes) {
      for (const bool fortran : {false, true}) {
        NdArray array{.dtype = dtype, .shape = shape, .fortran_order = fortran};
        array.data.resize(static_cast<std::size_t>(array.element_count()) * item_size(dtype));
        for (std::size_t i = 0; i < array.data.size(); ++i)
          array.data[i] = static_cast<std::byte>(dtype == DType::kBool ? (i % 2) : (i * 37 + 11));
        SCOPED_TRACE(std::string(to_string(dtype)) + " " + array.shape_string() +
                     (fortran ? " F" : " C"));
        const std::vector<std::byte> bytes = serialize_npy(array);
        const NdArray back = parse_npy(bytes, kNpyWhere);
        EXPECT_EQ(back.dtype, array.dtype);
        EXPECT_EQ(back.shape, array.shape);
        EXPECT_EQ(back.fortran_order, array.fortran_order);
        EXPECT_EQ(back.data, array.data);
      }
    }
  }
}

TEST(NpySerialize, WritesVersion1WithDataAlignedTo64Bytes) {
  for (const auto& shape :
       std::vector<std::vector<std::int64_t>>{{}, {1}, {6890, 3, 207}, {24, 6890}}) {
    NdArray array{.dtype = DType::kFloat32, .shape = shape};
    array.data.resize(static_cast<std::size_t>(array.element_count()) * 4);
    const std::vector<std::byte> bytes = serialize_npy(array);
    ASSERT_GE(bytes.size(), 64u);
    EXPECT_EQ(std::memcmp(bytes.data(), "\x93NUMPY\x01\x00", 8), 0);
    const std::size_t header_length =
        static_cast<std::size_t>(bytes[8]) | (static_cast<std::size_t>(bytes[9]) << 8);
    const std::size_t data_start = 10 + header_length;
    EXPECT_EQ(data_start % 64, 0u) << array.shape_string();
    EXPECT_EQ(bytes[data_start - 1], std::byte{'\n'});
    EXPECT_EQ(bytes.size() - data_start, array.data.size());
    const std::string header(reinterpret_cast<const char*>(bytes.data()) + 10, header_length);
    EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos) << header;
    EXPECT_NE(header.find("'fortran_order': False"), std::string::npos) << header;
  }
}

TEST(NpySerialize, OutputIsWhatTheSpecSays) {
  // The writer's bytes for a small array equal the bytes assembled here from the spec.
  const std::vector<std::int32_t> values = {1, 2, 3};
  const NdArray array = make_ndarray<std::int32_t>(values, {3});
  const std::vector<std::byte> bytes = serialize_npy(array);
  const std::string expected = npy(1, "{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }",
                                   le_bytes<std::int32_t>({1, 2, 3}));
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()), expected);
}

// -- malformed files
// -------------------------------------------------------------------------------

TEST(NpyErrors, WrongMagic) {
  std::string bytes = npy(1, dict("<f8", false, "(1,)"), le_bytes({1.0}));
  bytes[1] = 'M';
  EXPECT_TRUE(throws_error_with([&] { parse(bytes); }, {kNpyWhere, "magic", "\\x93NUMPY"}));
  EXPECT_TRUE(throws_error_with([&] { parse(""); }, {kNpyWhere, "magic"}));
  EXPECT_TRUE(throws_error_with([&] { parse("\x93NUM"); }, {kNpyWhere, "magic"}));
  EXPECT_TRUE(throws_error_with([&] { parse("PK\x03\x04 this is a zip"); }, {kNpyWhere, "magic"}));
}

TEST(NpyErrors, UnsupportedVersion) {
  std::string bytes = npy(2, dict("<f8", false, "(1,)"), le_bytes({1.0}));
  bytes[6] = '\x04';
  EXPECT_TRUE(
      throws_error_with([&] { parse(bytes); }, {kNpyWhere, "version 4", "expected 1, 2 or 3"}));
  bytes[6] = '\x00';
  EXPECT_TRUE(throws_error_with([&] { parse(bytes); }, {kNpyWhere, "version 0"}));
}

TEST(NpyErrors, TruncatedHeader) {
  // The magic and version, then only one of the two header-length bytes.
  EXPECT_TRUE(throws_error_with([&] { parse(std::string("\x93NUMPY\x01\x00\x76", 9)); },
                                {kNpyWhere, "truncated .npy header"}));
  // Version 2 needs four length bytes.
  EXPECT_TRUE(throws_error_with([&] { parse(std::string("\x93NUMPY\x02\x00\x76\x00\x00", 11)); },
                                {kNpyWhere, "truncated .npy header"}));
  // Cut in the middle of the dict.
  const std::string whole = npy(1, dict("<f8", false, "(1,)"), le_bytes({1.0}));
  EXPECT_TRUE(
      throws_error_with([&] { parse(whole.substr(0, 40)); }, {kNpyWhere, "truncated .npy header"}));
}

TEST(NpyErrors, HeaderLengthBeyondTheData) {
  std::string bytes = npy(1, dict("<f8", false, "(1,)"), le_bytes({1.0}));
  bytes[8] = '\xE8';  // declares 1000 bytes of header in a 136-byte file
  bytes[9] = '\x03';
  EXPECT_TRUE(throws_error_with([&] { parse(bytes); }, {kNpyWhere, "truncated .npy header", "1000"}));
  std::string v2 = npy(2, dict("<f8", false, "(1,)"), le_bytes({1.0}));
  v2[8] = v2[9] = v2[10] = v2[11] = '\xFF';  // 4 GiB
  EXPECT_TRUE(throws_error_with([&] { parse(v2); }, {kNpyWhere, "truncated .npy header"}));
}

TEST(NpyErrors, BadDictSyntax) {
  const std::string data = le_bytes({1.0});
  const std::vector<std::string> bad = {
      "{'descr' '<f8', 'fortran_order': False, 'shape': (1,), }",             // missing ':'
      "'descr': '<f8', 'fortran_order': False, 'shape': (1,)",                // no braces
      "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), ",             // unclosed
      "{'descr': '<f8' 'fortran_order': False, 'shape': (1,)}",               // missing ','
      "{'descr': <f8, 'fortran_order': False, 'shape': (1,)}",                // unquoted string
      "{'descr: '<f8', 'fortran_order': False, 'shape': (1,)}",               // unterminated key
      "{'descr': '<f8', 'fortran_order': false, 'shape': (1,)}",              // not a Python bool
      "{'descr': '<f8', 'fortran_order': False, 'shape': [1]}",               // list, not tuple
      "{'descr': '<f8', 'fortran_order': False, 'shape': (-1,)}",             // negative extent
      "{'descr': '<f8', 'fortran_order': False, 'shape': (1.5,)}",            // not an integer
      "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), 'extra': 1}",  // unknown key
      "",
  };
  for (const std::string& text : bad)
    EXPECT_TRUE(throws_error_with([&] { parse(npy(1, text, data)); }, {kNpyWhere, "bad .npy header"}))
        << text;
}

TEST(NpyErrors, MissingKey) {
  const std::string data = le_bytes({1.0});
  for (const std::string& text :
       {std::string("{'descr': '<f8', 'fortran_order': False}"),
        std::string("{'descr': '<f8', 'shape': (1,)}"),
        std::string("{'fortran_order': False, 'shape': (1,)}"), std::string("{}")})
    EXPECT_TRUE(throws_error_with([&] { parse(npy(1, text, data)); },
                                  {kNpyWhere, "'descr', 'fortran_order' and 'shape'"}))
        << text;
}

TEST(NpyErrors, UnsupportedDtypes) {
  const auto refused = [](std::string_view descr, const std::string& data,
                          std::initializer_list<std::string_view> extra) {
    const std::string bytes = npy(1, dict(descr, false, "(1,)"), data);
    std::vector<std::string_view> fragments = {kNpyWhere, "unsupported dtype '", descr,
                                               "expected little-endian"};
    fragments.insert(fragments.end(), extra);
    try {
      parse(bytes);
    } catch (const Error& e) {
      const std::string message = e.what();
      for (const std::string_view f : fragments)
        if (message.find(f) == std::string::npos)
          return ::testing::AssertionFailure() << "\"" << message << "\" lacks \"" << f << "\"";
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << descr << " was accepted";
  };
  EXPECT_TRUE(refused(">f8", le_bytes({1.0}), {"big-endian"}));
  EXPECT_TRUE(refused(">i4", std::string(4, '\0'), {"big-endian"}));
  EXPECT_TRUE(refused("|O", std::string(8, '\0'), {}));
  EXPECT_TRUE(refused("|O8", std::string(8, '\0'), {"object"}));
  EXPECT_TRUE(refused("<f2", std::string(2, '\0'), {}));
  EXPECT_TRUE(refused("<c16", std::string(16, '\0'), {}));
  EXPECT_TRUE(refused("<i2", std::string(2, '\0'), {}));
  EXPECT_TRUE(refused(">U4", std::string(16, '\0'), {"big-endian"}));
  EXPECT_TRUE(refused("|U4", std::string(16, '\0'), {}));
  EXPECT_TRUE(refused("|V8", std::string(8, '\0'), {}));
  EXPECT_TRUE(refused("|i4", std::string(4, '\0'), {}));  // a multi-byte type needs an order
  EXPECT_TRUE(refused("f8", std::string(8, '\0'), {}));
  // A structured dtype is a list of fields, not a string.
  EXPECT_TRUE(throws_error_with(
      [&] {
        parse(npy(1, "{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (1,)}", "xxxx"));
      },
      {kNpyWhere}));
}

TEST(NpyErrors, MoreThanThreeDimensions) {
  EXPECT_TRUE(
      throws_error_with([&] { parse(npy(1, dict("<f8", false, "(1, 1, 1, 1)"), le_bytes({1.0}))); },
                        {kNpyWhere, "at most 3 dimensions", "(1,1,1,1)"}));
}

TEST(NpyErrors, DataTooShortOrTooLong) {
  const std::string header = dict("<f8", false, "(3,)");
  EXPECT_TRUE(throws_error_with(
      [&] {
        parse(npy(1, header, le_bytes({1.0, 2.0})));
      },
      {kNpyWhere, "16 bytes", "expected 24", "float64 (3,)"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        parse(npy(1, header, le_bytes({1.0, 2.0, 3.0, 4.0})));
      },
      {kNpyWhere, "32 bytes", "expected 24"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        parse(npy(1, header, le_bytes({1.0, 2.0, 3.0}) + "x"));
      },
      {kNpyWhere, "25 bytes", "expected 24"}));
  EXPECT_TRUE(throws_error_with([&] { parse(npy(1, dict("<f4", false, "()"), "")); },
                                {kNpyWhere, "0 bytes", "expected 4"}));
}

TEST(NpyErrors, ShapeWhoseSizeOverflowsIsRefused) {
  // 2^32 · 2^32 · 2^32 elements: the byte count overflows 64 bits.
  EXPECT_TRUE(throws_error_with(
      [&] { parse(npy(1, dict("<f8", false, "(4294967296, 4294967296, 4294967296)"), "")); },
      {kNpyWhere}));
  EXPECT_TRUE(throws_error_with(
      [&] { parse(npy(1, dict("<f8", false, "(99999999999999999999,)"), "")); }, {kNpyWhere}));
}

TEST(NpyErrors, ShapeWhoseNonzeroExtentsOverflowIsRefused) {
  // A zero extent makes the array empty, but the other extents still multiply to 2^63, which
  // does not fit NdArray::element_count()'s int64 (numpy refuses such shapes as "too big").
  EXPECT_TRUE(throws_error_with(
      [&] { parse(npy(1, dict("|u1", false, "(4294967296, 2147483648, 0)"), "")); }, {kNpyWhere}));
}

// -- to_c_order conversions on parsed arrays
// --------------------------------------------------------

TEST(NpyToCOrder, RefusesValuesTheTargetCannotHold) {
  const NdArray big =
      parse(npy(1, dict("<u8", false, "(1,)"), le_bytes<std::uint64_t>({1ull << 63})));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<std::int64_t>(big, kNpyWhere); }, {kNpyWhere}));
  const NdArray u32 =
      parse(npy(1, dict("<u4", false, "(1,)"), le_bytes<std::uint32_t>({4294967295u})));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<std::int32_t>(u32, kNpyWhere); }, {kNpyWhere}));
  EXPECT_EQ(to_c_order<std::int64_t>(u32, kNpyWhere), (std::vector<std::int64_t>{4294967295}));
  const NdArray fraction = parse(npy(1, dict("<f8", false, "(1,)"), le_bytes({0.5})));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<std::int64_t>(fraction, kNpyWhere); }, {kNpyWhere}));
  const NdArray nan = parse(npy(1, dict("<f8", false, "(1,)"), le_bytes({std::nan("")})));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<std::int32_t>(nan, kNpyWhere); }, {kNpyWhere}));
  const NdArray inf =
      parse(npy(1, dict("<f4", false, "(1,)"), le_bytes({std::numeric_limits<float>::infinity()})));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<std::int64_t>(inf, kNpyWhere); }, {kNpyWhere}));
  const NdArray whole = parse(npy(1, dict("<f8", false, "(2,)"), le_bytes({-3.0, 4.0})));
  EXPECT_EQ(to_c_order<std::int32_t>(whole, kNpyWhere), (std::vector<std::int32_t>{-3, 4}));
}

TEST(NpyToCOrder, FloatsJustPastTheIntegerRangeAreRefused) {
  // 2^63 and 2^31 are exactly representable as floats but one past int64/int32's maximum;
  // converting them is undefined behaviour, so they must be refused, not cast.
  const NdArray two63 =
      parse(npy(1, dict("<f8", false, "(1,)"), le_bytes({9223372036854775808.0})));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<std::int64_t>(two63, kNpyWhere); }, {kNpyWhere}));
  const NdArray two31 = parse(npy(1, dict("<f4", false, "(1,)"), le_bytes({2147483648.0f})));
  EXPECT_TRUE(throws_error_with([&] { to_c_order<std::int32_t>(two31, kNpyWhere); }, {kNpyWhere}));
  // The minima themselves are fine.
  const NdArray min64 =
      parse(npy(1, dict("<f8", false, "(1,)"), le_bytes({-9223372036854775808.0})));
  EXPECT_EQ(to_c_order<std::int64_t>(min64, kNpyWhere),
            (std::vector<std::int64_t>{std::numeric_limits<std::int64_t>::min()}));
}

}  // namespace
}  // namespace smplsynth::io
