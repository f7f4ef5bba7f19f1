#include "smplsynth/io/numpy_pickle.hpp"

#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth::io {
namespace {

constexpr std::string_view kReconstruct = "numpy.core.multiarray._reconstruct";
constexpr std::string_view kScalar = "numpy.core.multiarray.scalar";
constexpr std::string_view kDtype = "numpy.dtype";
constexpr std::string_view kChumpyCh = "chumpy.ch.Ch";

// numpy.dtype(typestr, align, copy) with BUILD state (version, byteorder, ...).
DType decode_dtype(const PickleGraph& graph, PickleRef ref, std::string_view where) {
  if (graph.class_name(ref) != kDtype) fail(where, "expected a numpy.dtype");
  const PickleObject& dtype = graph.at(ref);
  const PickleObject& args =
      expect_pickle_kind(graph, dtype.arguments, PickleKind::kTuple, where, "dtype arguments");
  const auto code = args.items.empty() ? std::nullopt : graph.string_value(args.items[0]);
  if (!code || code->size() < 2) fail(where, "dtype: expected a type string such as 'f8'");
  char order = '<';
  if (dtype.state != kNoPickleRef) {
    const PickleObject& state = graph.at(dtype.state);
    if (state.kind == PickleKind::kTuple && state.items.size() >= 2)
      if (const auto text = graph.string_value(state.items[1]); text && text->size() == 1)
        order = (*text)[0];
  }
  if (order == '>') fail(where, "big-endian arrays are not supported");
  if ((*code)[0] == 'O') fail(where, "object arrays are not supported");
  std::size_t size = 0;
  for (const char c : code->substr(1)) {
    if (c < '0' || c > '9' || size > 64)
      fail(where, "unsupported dtype '" + std::string(*code) + "'");
    size = size * 10 + static_cast<std::size_t>(c - '0');
  }
  const std::optional<DType> result = dtype_from_code((*code)[0], size);
  if (!result)
    fail(where, "unsupported dtype '" + std::string(*code) +
                    "'; expected bool, uint8, int32, int64, uint32, uint64, float32 or float64");
  return *result;
}

std::vector<std::int64_t> decode_shape(const PickleGraph& graph, PickleRef ref,
                                       std::string_view where) {
  const PickleObject& tuple =
      expect_pickle_kind(graph, ref, PickleKind::kTuple, where, "array shape");
  std::vector<std::int64_t> shape;
  for (const PickleRef item : tuple.items) {
    const std::int64_t extent = expect_pickle_int(graph, item, where, "array shape");
    if (extent < 0) fail(where, "array shape has a negative extent");
    shape.push_back(extent);
  }
  return shape;
}

// Copies raw element bytes into an array after checking that their length matches the shape.
NdArray make_array(DType dtype, std::vector<std::int64_t> shape, bool fortran, std::string_view raw,
                   std::string_view where) {
  NdArray array{.dtype = dtype, .shape = std::move(shape), .fortran_order = fortran};
  const std::optional<std::uint64_t> expected = byte_count(dtype, array.shape);
  if (!expected) fail(where, "array too large: shape " + array.shape_string());
  if (raw.size() != *expected)
    fail(where, "array data has " + std::to_string(raw.size()) + " bytes, expected " +
                    std::to_string(*expected) + " for " + std::string(to_string(dtype)) + " " +
                    array.shape_string());
  const auto* first = reinterpret_cast<const std::byte*>(raw.data());
  array.data.assign(first, first + raw.size());
  return array;
}

// _reconstruct(ndarray, (0,), b'b') then BUILD with (version, shape, dtype, is_fortran, data);
// numpy also accepts the state without its leading version.
NdArray decode_reconstructed(const PickleGraph& graph, PickleRef ref, std::string_view where) {
  const PickleObject& object = graph.at(ref);
  if (object.state == kNoPickleRef) fail(where, "numpy array without state");
  const PickleObject& state =
      expect_pickle_kind(graph, object.state, PickleKind::kTuple, where, "numpy array state");
  const std::size_t skip = state.items.size() == 5 ? 1 : 0;
  if (state.items.size() != 4 + skip)
    fail(where,
         "numpy array state: expected 4 or 5 items, got " + std::to_string(state.items.size()));
  std::vector<std::int64_t> shape = decode_shape(graph, state.items[skip], where);
  const DType dtype = decode_dtype(graph, state.items[skip + 1], where);
  const bool fortran = expect_pickle_int(graph, state.items[skip + 2], where, "is_fortran") != 0;
  const auto raw = graph.string_value(state.items[skip + 3]);
  if (!raw) fail(where, "numpy array data: expected bytes (object arrays are not supported)");
  return make_array(dtype, std::move(shape), fortran, *raw, where);
}

// numpy.core.multiarray.scalar(dtype, bytes): a 0-d array.
NdArray decode_scalar(const PickleGraph& graph, PickleRef ref, std::string_view where) {
  const PickleObject& args =
      expect_pickle_kind(graph, graph.at(ref).arguments, PickleKind::kTuple, where, "numpy scalar");
  if (args.items.size() != 2) fail(where, "numpy scalar: expected (dtype, bytes)");
  const DType dtype = decode_dtype(graph, args.items[0], where);
  const auto raw = graph.string_value(args.items[1]);
  if (!raw) fail(where, "numpy scalar: expected bytes");
  return make_array(dtype, {}, false, *raw, where);
}

std::optional<PickleRef> state_entry(const PickleGraph& graph, PickleRef ref,
                                     std::string_view key) {
  const PickleRef state = graph.at(ref).state;
  if (state == kNoPickleRef) return std::nullopt;
  return graph.find(state, key);
}

}  // namespace

UnpicklePolicy smpl_pickle_policy() {
  UnpicklePolicy policy;
  policy.allowed_globals = {
      std::string(kReconstruct),
      std::string(kScalar),
      "numpy.ndarray",
      std::string(kDtype),
      "chumpy.*",
      "scipy.sparse.csc.csc_matrix",
      "scipy.sparse.csr.csr_matrix",
      "builtins.set",
      "builtins.frozenset",
      "builtins.bytes",
      "builtins.object",
      "copyreg._reconstructor",
      "_codecs.encode",
  };
  policy.module_aliases = {{"numpy._core", "numpy.core"},
                           {"scipy.sparse._csc", "scipy.sparse.csc"},
                           {"scipy.sparse._csr", "scipy.sparse.csr"}};
  return policy;
}

std::optional<NdArray> decode_ndarray(const PickleGraph& graph, PickleRef ref,
                                      std::string_view where) {
  const std::string_view name = graph.class_name(ref);
  if (name == kReconstruct) return decode_reconstructed(graph, ref, where);
  if (name == kScalar) return decode_scalar(graph, ref, where);
  if (name == kChumpyCh) {
    const auto x = state_entry(graph, ref, "x");
    if (!x) fail(where, "chumpy Ch without an 'x' array in its state");
    // A Ch wraps an array; never follow a chain of Ch objects (cycles are possible in a graph).
    if (graph.class_name(*x) == kChumpyCh) fail(where, "chumpy Ch wrapping another Ch");
    auto array = decode_ndarray(graph, *x, where);
    if (!array) fail(where, "chumpy Ch whose 'x' is not a numpy array");
    return array;
  }
  return std::nullopt;
}

std::optional<SparseArray> decode_sparse(const PickleGraph& graph, PickleRef ref,
                                         std::string_view where) {
  const std::string_view name = graph.class_name(ref);
  const bool csc = name == "scipy.sparse.csc.csc_matrix";
  if (!csc && name != "scipy.sparse.csr.csr_matrix") return std::nullopt;
  SparseArray sparse;
  sparse.column_major = csc;
  auto shape = state_entry(graph, ref, "_shape");
  if (!shape) shape = state_entry(graph, ref, "shape");
  if (!shape) fail(where, "scipy sparse matrix without a shape");
  const std::vector<std::int64_t> extents = decode_shape(graph, *shape, where);
  if (extents.size() != 2) fail(where, "scipy sparse matrix shape must have 2 extents");
  sparse.rows = extents[0];
  sparse.cols = extents[1];
  const auto member = [&](std::string_view key) {
    const auto entry = state_entry(graph, ref, key);
    if (!entry) fail(where, "scipy sparse matrix without '" + std::string(key) + "'");
    auto array = decode_ndarray(graph, *entry, join_context(where, key));
    if (!array) fail(where, "scipy sparse matrix: '" + std::string(key) + "' is not an array");
    return std::move(*array);
  };
  sparse.data = member("data");
  sparse.indices = member("indices");
  sparse.indptr = member("indptr");
  return sparse;
}

}  // namespace smplsynth::io
