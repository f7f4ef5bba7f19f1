// Building pickles opcode by opcode (Python's Lib/pickletools.py documents each), for tests.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace smplsynth::testing::pickle_bytes {

// One opcode byte followed by its argument bytes. (Built by appending: GCC 12 warns falsely about
// `"K" + std::string(...)` here, -Wrestrict.)
inline std::string op(int opcode, std::string_view argument = {}) {
  std::string out;
  out.push_back(static_cast<char>(opcode));
  out.append(argument);
  return out;
}
inline std::string byte(int value) {
  return op(value);
}
// `value` as `width` little-endian bytes.
inline std::string le(std::uint64_t value, int width) {
  std::string out;
  for (int i = 0; i < width; ++i)
    out.push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
  return out;
}
inline std::string proto(int version) {
  return op(0x80, byte(version));
}
inline std::string binint1(int value) {
  return op('K', byte(value));
}
inline std::string binint2(int value) {
  return op('M', le(static_cast<std::uint64_t>(value), 2));
}
inline std::string binint(std::int32_t value) {
  return op('J', le(static_cast<std::uint32_t>(value), 4));
}
inline std::string short_binstring(std::string_view s) {
  return op('U', byte(static_cast<int>(s.size()))).append(s);
}
inline std::string binstring(std::string_view s) {
  return op('T', le(s.size(), 4)).append(s);
}
inline std::string binunicode(std::string_view s) {
  return op('X', le(s.size(), 4)).append(s);
}
inline std::string short_binunicode(std::string_view s) {
  return op(0x8c, byte(static_cast<int>(s.size()))).append(s);
}
inline std::string binput(int index) {
  return op('q', byte(index));
}
inline std::string binget(int index) {
  return op('h', byte(index));
}
inline std::string long_binput(std::uint32_t index) {
  return op('r', le(index, 4));
}
inline std::string long_binget(std::uint32_t index) {
  return op('j', le(index, 4));
}
inline std::string global(std::string_view module, std::string_view name) {
  return op('c', module).append("\n").append(name).append("\n");
}
inline const std::string kTuple1 = byte(0x85), kTuple2 = byte(0x86), kTuple3 = byte(0x87);
inline const std::string kNewTrue = byte(0x88), kNewFalse = byte(0x89), kNewObj = byte(0x81);
inline const std::string kStackGlobal = byte(0x93);

// numpy.dtype(code, 0, 1) with state (3, order, None, None, None, -1, -1, 0), as numpy writes it.
inline std::string dtype(std::string_view code, std::string_view order = "<") {
  return global("numpy", "dtype") + short_binstring(code) + binint1(0) + binint1(1) + kTuple3 +
         "R" + "(" + binint1(3) + short_binstring(order) + "NNN" + binint(-1) + binint(-1) +
         binint1(0) + "tb";
}

// An ndarray: _reconstruct(ndarray, (0,), 'b') then BUILD (1, shape, dtype, is_fortran, data).
// `shape` is the pickled shape tuple.
inline std::string ndarray_ops(std::string_view shape, const std::string& dtype_ops, bool fortran,
                               std::string_view data) {
  return global("numpy.core.multiarray", "_reconstruct") + global("numpy", "ndarray") + binint1(0) +
         kTuple1 + short_binstring("b") + kTuple3 + "R" + "(" + binint1(1) + std::string(shape) +
         dtype_ops + (fortran ? kNewTrue : kNewFalse) + binstring(data) + "tb";
}

// scipy.sparse.csc.csc_matrix (cls "csc") or ._csr.csr_matrix ("csr") via NEWOBJ with state
// {_shape, format, maxprint, data, indices, indptr}; an empty entry is left out.
inline std::string sparse_ops(std::string_view cls, const std::string& shape_entry,
                              const std::string& data, const std::string& indices,
                              const std::string& indptr) {
  std::string ops = global("scipy.sparse.csc", "csc_matrix");
  if (cls == "csr") ops = global("scipy.sparse._csr", "csr_matrix");
  ops += binint1(0) + kTuple1 + kNewObj + "}" + "(" + shape_entry + short_binstring("format") +
         short_binstring(std::string(cls)) + short_binstring("maxprint") + binint1(50);
  if (!data.empty()) ops += short_binstring("data") + data;
  if (!indices.empty()) ops += short_binstring("indices") + indices;
  if (!indptr.empty()) ops += short_binstring("indptr") + indptr;
  return ops + "ub";
}

}  // namespace smplsynth::testing::pickle_bytes
