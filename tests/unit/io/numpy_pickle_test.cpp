// Tests for smplsynth/io/numpy_pickle.hpp: numpy arrays, chumpy Ch objects and scipy sparse
// matrices decoded from the pickled tiny model fixtures (tests/data/README.md), which hold the same
// numbers as tiny_model.npz bit for bit, and from hand-assembled malformed pickles.
#include "smplsynth/io/numpy_pickle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/io/pickle.hpp"
#include "support/pickle_bytes.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::throws_error_with;

// -- the fixtures
// ----------------------------------------------------------------------------------

struct Fixture {
  std::string name;
  PickleGraph graph;
};

PickleGraph load_fixture(const std::string& name) {
  const std::vector<std::byte> bytes = read_file_bytes(data_path(name));
  return unpickle(bytes, smpl_pickle_policy(), name);
}

const NpzArrays& npz() {
  static const NpzArrays arrays = read_npz(data_path("tiny_model.npz"));
  return arrays;
}

class NumpyPickleFixture : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    graph_ = load_fixture(GetParam());
    ASSERT_EQ(graph_.at(graph_.root()).kind, PickleKind::kDict);
  }
  PickleRef entry(std::string_view key) const {
    const auto ref = graph_.find(graph_.root(), key);
    if (!ref) ADD_FAILURE() << "no key " << key;
    return ref.value_or(graph_.root());
  }
  NdArray array(std::string_view key) const {
    const std::string where = GetParam() + ": " + std::string(key);
    const std::optional<NdArray> decoded = decode_ndarray(graph_, entry(key), where);
    if (!decoded) {
      ADD_FAILURE() << key << " is not an array";
      return {};
    }
    return *decoded;
  }
  PickleGraph graph_;
};

std::vector<double> densify(const SparseArray& sparse) {
  const auto data = to_c_order<double>(sparse.data, "data");
  const auto indices = to_c_order<std::int64_t>(sparse.indices, "indices");
  const auto indptr = to_c_order<std::int64_t>(sparse.indptr, "indptr");
  std::vector<double> dense(static_cast<std::size_t>(sparse.rows * sparse.cols), 0.0);
  const std::int64_t outer = sparse.column_major ? sparse.cols : sparse.rows;
  EXPECT_EQ(static_cast<std::int64_t>(indptr.size()), outer + 1);
  for (std::int64_t o = 0; o < outer && o + 1 < static_cast<std::int64_t>(indptr.size()); ++o)
    for (std::int64_t k = indptr[o]; k < indptr[o + 1]; ++k) {
      const std::int64_t r = sparse.column_major ? indices[k] : o;
      const std::int64_t c = sparse.column_major ? o : indices[k];
      dense[static_cast<std::size_t>(r * sparse.cols + c)] = data[k];
    }
  return dense;
}

TEST_P(NumpyPickleFixture, HasTheOfficialKeys) {
  const std::vector<std::string> keys = graph_.string_keys(graph_.root());
  for (const char* key :
       {"J_regressor", "weights", "posedirs", "v_template", "shapedirs", "J", "kintree_table", "f",
        "bs_style", "bs_type", "weights_prior", "vert_sym_idxs"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
  EXPECT_EQ(graph_.string_value(entry("bs_style")), std::optional<std::string_view>("lbs"));
  EXPECT_EQ(graph_.class_name(entry("v_template")), "chumpy.ch.Ch");
}

TEST_P(NumpyPickleFixture, VTemplateIsTheNpzArrayBitForBit) {
  const NdArray v_template = array("v_template");
  const NdArray& expected = npz().at("v_template");
  EXPECT_EQ(v_template.dtype, DType::kFloat64);
  EXPECT_EQ(v_template.shape, (std::vector<std::int64_t>{42, 3}));
  EXPECT_FALSE(v_template.fortran_order);
  EXPECT_EQ(v_template.data, expected.data);
}

TEST_P(NumpyPickleFixture, ChArraysEqualTheNpzInCOrder) {
  for (const char* key : {"shapedirs", "posedirs", "weights"}) {
    SCOPED_TRACE(key);
    const NdArray decoded = array(key);
    const NdArray& expected = npz().at(key);
    EXPECT_EQ(decoded.dtype, expected.dtype);
    EXPECT_EQ(decoded.shape, expected.shape);
    const std::vector<double> values = to_c_order<double>(decoded, key);
    const std::vector<double> reference = to_c_order<double>(expected, key);
    ASSERT_EQ(values.size(), reference.size());
    EXPECT_EQ(std::memcmp(values.data(), reference.data(), values.size() * sizeof(double)), 0);
  }
}

TEST_P(NumpyPickleFixture, JRegressorIsCscAndDensifiesToTheNpzArray) {
  const PickleRef ref = entry("J_regressor");
  EXPECT_FALSE(decode_ndarray(graph_, ref, "J_regressor").has_value());
  const std::optional<SparseArray> sparse =
      decode_sparse(graph_, ref, GetParam() + ": J_regressor");
  ASSERT_TRUE(sparse.has_value());
  EXPECT_TRUE(sparse->column_major);
  EXPECT_EQ(sparse->rows, 24);
  EXPECT_EQ(sparse->cols, 42);
  EXPECT_EQ(sparse->data.dtype, DType::kFloat64);
  EXPECT_EQ(sparse->indices.dtype, DType::kInt32);
  EXPECT_EQ(sparse->indptr.dtype, DType::kInt32);
  EXPECT_EQ(sparse->indptr.shape, (std::vector<std::int64_t>{43}));
  EXPECT_EQ(sparse->indices.element_count(), sparse->data.element_count());
  EXPECT_EQ(densify(*sparse), to_c_order<double>(npz().at("J_regressor"), "J_regressor"));
}

TEST_P(NumpyPickleFixture, KintreeTableIsUint32WithTheRootParent) {
  const NdArray kintree = array("kintree_table");
  EXPECT_EQ(kintree.dtype, DType::kUInt32);
  EXPECT_EQ(kintree.shape, (std::vector<std::int64_t>{2, 24}));
  const std::vector<std::int64_t> values = to_c_order<std::int64_t>(kintree, "kintree_table");
  EXPECT_EQ(values[0], 4294967295);  // uint32(-1)
  std::vector<std::int64_t> expected = to_c_order<std::int64_t>(npz().at("kintree_table"), "k");
  expected[0] = 4294967295;
  EXPECT_EQ(values, expected);
  const NdArray faces = array("f");
  EXPECT_EQ(faces.dtype, DType::kUInt32);
  EXPECT_EQ(to_c_order<std::int64_t>(faces, "f"), to_c_order<std::int64_t>(npz().at("f"), "f"));
}

TEST_P(NumpyPickleFixture, PlainNdarraysDecodeToo) {
  const NdArray prior = array("weights_prior");
  EXPECT_EQ(prior.shape, (std::vector<std::int64_t>{42, 24}));
  const NdArray sym = array("vert_sym_idxs");
  EXPECT_EQ(sym.dtype, DType::kInt64);
  EXPECT_EQ(sym.shape, (std::vector<std::int64_t>{42}));
}

TEST_P(NumpyPickleFixture, ChumpyExpressionIsNotAnArray) {
  const PickleRef j = entry("J");
  EXPECT_EQ(graph_.class_name(j), "chumpy.ch_ops.add");
  EXPECT_EQ(decode_ndarray(graph_, j, "J"), std::nullopt);
  EXPECT_EQ(decode_sparse(graph_, j, "J"), std::nullopt);
  // Neither are strings, nor the root dict.
  EXPECT_EQ(decode_ndarray(graph_, entry("bs_style"), "bs_style"), std::nullopt);
  EXPECT_EQ(decode_ndarray(graph_, graph_.root(), "root"), std::nullopt);
  EXPECT_EQ(decode_sparse(graph_, entry("v_template"), "v_template"), std::nullopt);
}

TEST_P(NumpyPickleFixture, EveryValueDecodesOrIsSkipped) {
  // What a model loader does: each value is an array, a sparse matrix, or ignored; none throws.
  for (const std::string& key : graph_.string_keys(graph_.root())) {
    const PickleRef ref = entry(key);
    EXPECT_NO_THROW({
      if (!decode_ndarray(graph_, ref, key)) (void)decode_sparse(graph_, ref, key);
    }) << key;
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, NumpyPickleFixture,
                         ::testing::Values("tiny_model_py2.pkl", "tiny_model_py3.pkl"),
                         [](const auto& info) {
                           return info.param.find("py2") != std::string::npos ? std::string("Py2")
                                                                              : std::string("Py3");
                         });

TEST(NumpyPickle, Py3ShapedirsIsStoredInFortranOrder) {
  const PickleGraph graph = load_fixture("tiny_model_py3.pkl");
  const auto shapedirs = decode_ndarray(graph, *graph.find(graph.root(), "shapedirs"), "shapedirs");
  ASSERT_TRUE(shapedirs.has_value());
  EXPECT_TRUE(shapedirs->fortran_order);
  EXPECT_EQ(shapedirs->shape, (std::vector<std::int64_t>{42, 3, 10}));
  // Its raw bytes differ from the C-order npz bytes; its C-order values do not.
  EXPECT_NE(shapedirs->data, npz().at("shapedirs").data);
  EXPECT_EQ(to_c_order<double>(*shapedirs, "s"), to_c_order<double>(npz().at("shapedirs"), "s"));
}

// -- hand-assembled numpy pickles
// -------------------------------------------------------------------

using namespace smplsynth::testing::pickle_bytes;

const std::string kProto2 = proto(2);

template <class T>
std::string raw(std::initializer_list<T> values) {
  std::string out(values.size() * sizeof(T), '\0');
  std::memcpy(out.data(), std::data(values), out.size());
  return out;
}

// A chumpy Ch whose state dict maps 'x' to the objects `x_ops` pushes.
std::string ch_ops(const std::string& x_ops) {
  return global("chumpy.ch", "Ch") + ")" + kNewObj + "}" + short_binstring("x") + x_ops + "sb";
}

PickleGraph load(const std::string& ops) {
  const std::string bytes = kProto2 + ops + ".";
  return unpickle(std::as_bytes(std::span(bytes.data(), bytes.size())), smpl_pickle_policy(),
                  "hand.pkl");
}

std::optional<NdArray> decode(const std::string& ops, std::string_view where = "hand.pkl: arr") {
  const PickleGraph graph = load(ops);
  return decode_ndarray(graph, graph.root(), where);
}

const std::string kShape2 = binint1(2) + kTuple1;
const std::string kShape23 = binint1(2) + binint1(3) + kTuple2;

TEST(NumpyPickleHandMade, WellFormedArrays) {
  const auto vector = decode(ndarray_ops(kShape2, dtype("f8"), false, raw({1.5, -2.0})));
  ASSERT_TRUE(vector.has_value());
  EXPECT_EQ(vector->dtype, DType::kFloat64);
  EXPECT_EQ(to_c_order<double>(*vector, "v"), (std::vector<double>{1.5, -2.0}));

  // Fortran order (2, 3) int32, storage 0 3 1 4 2 5; numpy.loads gives [[0 1 2] [3 4 5]].
  const auto matrix =
      decode(ndarray_ops(kShape23, dtype("i4"), true, raw<std::int32_t>({0, 3, 1, 4, 2, 5})));
  ASSERT_TRUE(matrix.has_value());
  EXPECT_TRUE(matrix->fortran_order);
  EXPECT_EQ(to_c_order<std::int32_t>(*matrix, "m"), (std::vector<std::int32_t>{0, 1, 2, 3, 4, 5}));

  // Old numpy wrote the dtype's flags as ints; is_fortran as an int works too.
  const std::string old_dtype =
      global("numpy", "dtype") + short_binstring("u4") + binint1(0) + binint1(1) + kTuple3 + "R" +
      "(" + binint1(3) + short_binstring("|") + "NNN" + binint(-1) + binint(-1) + binint1(0) + "tb";
  const auto u32 =
      decode(ndarray_ops(kShape2, old_dtype, false, raw<std::uint32_t>({4294967295u, 7})));
  ASSERT_TRUE(u32.has_value());
  EXPECT_EQ(u32->dtype, DType::kUInt32);

  // A 4-item state (no version) is accepted, as numpy accepts it.
  const std::string four = global("numpy.core.multiarray", "_reconstruct") +
                           global("numpy", "ndarray") + binint1(0) + kTuple1 +
                           short_binstring("b") + kTuple3 + "R" + "(" + kShape2 + dtype("f4") +
                           kNewFalse + binstring(raw<float>({1, 2})) + "tb";
  ASSERT_TRUE(decode(four).has_value());

  // A 0-d array and a numpy scalar (numpy.core.multiarray.scalar(dtype, bytes)).
  const auto zero_d = decode(ndarray_ops(")", dtype("f8"), false, raw({2.5})));
  ASSERT_TRUE(zero_d.has_value());
  EXPECT_TRUE(zero_d->shape.empty());
  const auto scalar = decode(global("numpy.core.multiarray", "scalar") + dtype("f8") +
                             short_binstring(raw({2.5})) + kTuple2 + "R");
  ASSERT_TRUE(scalar.has_value());
  EXPECT_TRUE(scalar->shape.empty());
  EXPECT_EQ(to_c_order<double>(*scalar, "s"), (std::vector<double>{2.5}));

  // A Ch wrapping an array; and the numpy._core spelling of numpy 2.
  const auto ch = decode(ch_ops(ndarray_ops(kShape2, dtype("f8"), false, raw({3.0, 4.0}))));
  ASSERT_TRUE(ch.has_value());
  EXPECT_EQ(to_c_order<double>(*ch, "ch"), (std::vector<double>{3.0, 4.0}));
  const std::string numpy2 = global("numpy._core.multiarray", "_reconstruct") +
                             global("numpy", "ndarray") + binint1(0) + kTuple1 +
                             short_binstring("b") + kTuple3 + "R" + "(" + binint1(1) + kShape2 +
                             dtype("b1") + kNewFalse + binstring(std::string("\x01\x00", 2)) + "tb";
  ASSERT_TRUE(decode(numpy2).has_value());
}

TEST(NumpyPickleHandMade, ObjectDtypeIsAnError) {
  // np.array([None, 1], dtype=object) pickles as dtype 'O8' with a list as its data.
  const std::string ops = global("numpy.core.multiarray", "_reconstruct") +
                          global("numpy", "ndarray") + binint1(0) + kTuple1 + short_binstring("b") +
                          kTuple3 + "R" + "(" + binint1(1) + kShape2 + dtype("O8", "|") +
                          kNewFalse + "(N" + binint1(1) + "l" + "tb";
  EXPECT_TRUE(throws_error_with([&] { decode(ops); }, {"hand.pkl: arr", "object"}));
  // Data that is not bytes is refused even with a numeric dtype.
  const std::string list_data = global("numpy.core.multiarray", "_reconstruct") +
                                global("numpy", "ndarray") + binint1(0) + kTuple1 +
                                short_binstring("b") + kTuple3 + "R" + "(" + binint1(1) + kShape2 +
                                dtype("f8") + kNewFalse + "(N" + binint1(1) + "l" + "tb";
  EXPECT_TRUE(throws_error_with([&] { decode(list_data); }, {"hand.pkl: arr", "expected bytes"}));
}

TEST(NumpyPickleHandMade, DataLengthMismatchIsAnError) {
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ndarray_ops(binint1(3) + kTuple1, dtype("f8"), false, raw({1.0, 2.0})));
      },
      {"hand.pkl: arr", "16 bytes", "expected 24"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ndarray_ops(kShape2, dtype("f8"), false, raw({1.0, 2.0}) + "!"));
      },
      {"hand.pkl: arr", "17 bytes"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(global("numpy.core.multiarray", "scalar") + dtype("f8") + short_binstring("1234") +
               kTuple2 + "R");
      },
      {"hand.pkl: arr", "4 bytes", "expected 8"}));
  // A Ch reports its own `where` for the array inside it.
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ch_ops(ndarray_ops(kShape2, dtype("f4"), false, "xyz")), "model.pkl: v_template");
      },
      {"model.pkl: v_template", "3 bytes", "expected 8"}));
}

TEST(NumpyPickleHandMade, BigEndianDtypeIsAnError) {
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ndarray_ops(kShape2, dtype("f8", ">"), false, raw({1.0, 2.0})));
      },
      {"hand.pkl: arr", "big-endian"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ch_ops(ndarray_ops(kShape2, dtype("i4", ">"), false, raw<std::int32_t>({1, 2}))),
               "m.pkl: f");
      },
      {"m.pkl: f", "big-endian"}));
}

TEST(NumpyPickleHandMade, UnsupportedDtypesAreErrors) {
  for (const char* code : {"c16", "f2", "i2", "U4", "V8", "S3", "f", "f99999999999999999999"}) {
    EXPECT_TRUE(throws_error_with(
        [&] { decode(ndarray_ops(kShape2, dtype(code), false, std::string(16, '\0'))); },
        {"hand.pkl: arr"}))
        << code;
  }
  // The dtype slot must hold a numpy.dtype.
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ndarray_ops(kShape2, short_binstring("f8"), false, raw({1.0, 2.0})));
      },
      {"hand.pkl: arr", "numpy.dtype"}));
}

TEST(NumpyPickleHandMade, MalformedStatesAreErrors) {
  const std::string reconstruct = global("numpy.core.multiarray", "_reconstruct") +
                                  global("numpy", "ndarray") + binint1(0) + kTuple1 +
                                  short_binstring("b") + kTuple3 + "R";
  EXPECT_TRUE(throws_error_with([&] { decode(reconstruct); }, {"hand.pkl: arr", "without state"}));
  EXPECT_TRUE(throws_error_with([&] { decode(reconstruct + "}b"); }, {"hand.pkl: arr", "state"}));
  EXPECT_TRUE(throws_error_with([&] { decode(reconstruct + "(" + binint1(1) + kShape2 + "tb"); },
                                {"hand.pkl: arr", "4 or 5 items"}));
  // Shape must be a tuple of non-negative ints.
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ndarray_ops(binint1(2), dtype("f8"), false, raw({1.0, 2.0})));
      },
      {"hand.pkl: arr", "shape"}));
  EXPECT_TRUE(
      throws_error_with([&] { decode(ndarray_ops(binint(-2) + kTuple1, dtype("f8"), false, "")); },
                        {"hand.pkl: arr", "negative"}));
  EXPECT_TRUE(throws_error_with([&] { decode(ndarray_ops("N" + kTuple1, dtype("f8"), false, "")); },
                                {"hand.pkl: arr", "shape"}));
  // A shape whose byte count is absurd is refused before anything is allocated.
  const std::string huge = binint(1 << 30) + binint(1 << 30) + binint(1 << 30) + kTuple3;
  EXPECT_TRUE(throws_error_with([&] { decode(ndarray_ops(huge, dtype("f8"), false, "")); },
                                {"hand.pkl: arr", "too large"}));
  // A scalar needs (dtype, bytes).
  EXPECT_TRUE(throws_error_with(
      [&] { decode(global("numpy.core.multiarray", "scalar") + dtype("f8") + kTuple1 + "R"); },
      {"hand.pkl: arr", "scalar"}));
}

TEST(NumpyPickleHandMade, MalformedChIsAnError) {
  const std::string no_x =
      global("chumpy.ch", "Ch") + ")" + kNewObj + "}" + short_binstring("a") + "N" + "sb";
  EXPECT_TRUE(throws_error_with([&] { decode(no_x); }, {"hand.pkl: arr", "'x'"}));
  const std::string no_state = global("chumpy.ch", "Ch") + ")" + kNewObj;
  EXPECT_TRUE(throws_error_with([&] { decode(no_state); }, {"hand.pkl: arr", "'x'"}));
  EXPECT_TRUE(throws_error_with([&] { decode(ch_ops(binint1(5))); },
                                {"hand.pkl: arr", "not a numpy array"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        decode(ch_ops(ch_ops(ndarray_ops(kShape2, dtype("f8"), false, raw({1.0, 2.0})))));
      },
      {"hand.pkl: arr", "another Ch"}));
}

TEST(NumpyPickleHandMade, NonArraysAreNullopt) {
  EXPECT_EQ(decode(binint1(5)), std::nullopt);
  EXPECT_EQ(decode("N"), std::nullopt);
  EXPECT_EQ(decode("}"), std::nullopt);
  EXPECT_EQ(decode(short_binstring("array")), std::nullopt);
  EXPECT_EQ(decode(global("numpy", "ndarray")), std::nullopt);  // the class itself
  EXPECT_EQ(decode(global("chumpy.ch_ops", "add") + ")" + kNewObj), std::nullopt);
  const PickleGraph graph = load(binint1(5));
  EXPECT_EQ(decode_sparse(graph, graph.root(), "x"), std::nullopt);
}

TEST(NumpyPickleHandMade, SparseMatrices) {
  // [[1 0] [0 2] [3 0]] as CSC: data 1 3 2, indices 0 2 1, indptr 0 2 3.
  const std::string shape = short_binstring("_shape") + binint1(3) + binint1(2) + kTuple2;
  const std::string data =
      ndarray_ops(binint1(3) + kTuple1, dtype("f8"), false, raw({1.0, 3.0, 2.0}));
  const std::string indices =
      ndarray_ops(binint1(3) + kTuple1, dtype("i4"), false, raw<std::int32_t>({0, 2, 1}));
  const std::string indptr =
      ndarray_ops(binint1(3) + kTuple1, dtype("i4"), false, raw<std::int32_t>({0, 2, 3}));
  {
    const PickleGraph graph = load(sparse_ops("csc", shape, data, indices, indptr));
    const auto sparse = decode_sparse(graph, graph.root(), "s");
    ASSERT_TRUE(sparse.has_value());
    EXPECT_TRUE(sparse->column_major);
    EXPECT_EQ(densify(*sparse), (std::vector<double>{1, 0, 0, 2, 3, 0}));
    EXPECT_EQ(decode_ndarray(graph, graph.root(), "s"), std::nullopt);
  }
  {
    // The same numbers read as CSR of shape (2, 3) are the transpose; new module path, 'shape' key.
    const std::string csr_shape = short_binstring("shape") + binint1(2) + binint1(3) + kTuple2;
    const PickleGraph graph = load(sparse_ops("csr", csr_shape, data, indices, indptr));
    const auto sparse = decode_sparse(graph, graph.root(), "s");
    ASSERT_TRUE(sparse.has_value());
    EXPECT_FALSE(sparse->column_major);
    EXPECT_EQ(densify(*sparse), (std::vector<double>{1, 0, 3, 0, 2, 0}));
  }
  {
    const PickleGraph graph = load(sparse_ops("csc", shape, data, "", indptr));
    EXPECT_TRUE(throws_error_with([&] { decode_sparse(graph, graph.root(), "m.pkl: J_regressor"); },
                                  {"m.pkl: J_regressor", "'indices'"}));
  }
  {
    const PickleGraph graph = load(sparse_ops("csc", "", data, indices, indptr));
    EXPECT_TRUE(throws_error_with([&] { decode_sparse(graph, graph.root(), "m.pkl: J_regressor"); },
                                  {"m.pkl: J_regressor", "shape"}));
  }
  {
    const std::string three =
        short_binstring("_shape") + binint1(3) + binint1(2) + binint1(1) + kTuple3;
    const PickleGraph graph = load(sparse_ops("csc", three, data, indices, indptr));
    EXPECT_TRUE(throws_error_with([&] { decode_sparse(graph, graph.root(), "m.pkl: J_regressor"); },
                                  {"m.pkl: J_regressor", "2 extents"}));
  }
  {
    const PickleGraph graph = load(sparse_ops("csc", shape, binint1(1), indices, indptr));
    EXPECT_TRUE(throws_error_with([&] { decode_sparse(graph, graph.root(), "m.pkl: J_regressor"); },
                                  {"m.pkl: J_regressor", "'data'"}));
  }
  {
    const std::string bad =
        ndarray_ops(binint1(3) + kTuple1, dtype("f8", ">"), false, raw({1.0, 3.0, 2.0}));
    const PickleGraph graph = load(sparse_ops("csc", shape, bad, indices, indptr));
    EXPECT_TRUE(throws_error_with([&] { decode_sparse(graph, graph.root(), "m.pkl: J_regressor"); },
                                  {"m.pkl: J_regressor", "data", "big-endian"}));
  }
}

}  // namespace
}  // namespace smplsynth::io
