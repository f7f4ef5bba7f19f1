#include "support/official_model_files.hpp"

#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/body/model_file.hpp"
#include "support/pickle_bytes.hpp"
#include "support/test_data.hpp"

namespace smplsynth::testing {
namespace {

using namespace pickle_bytes;

std::string_view bytes_of(const std::vector<std::byte>& data) {
  return {reinterpret_cast<const char*>(data.data()), data.size()};
}

template <class T>
std::string_view bytes_of(const std::vector<T>& values) {
  return {reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)};
}

// A shape as a pickled tuple: MARK, the extents, TUPLE.
std::string shape_tuple(const std::vector<std::int64_t>& shape) {
  std::string ops = "(";
  for (const std::int64_t extent : shape)
    ops += binint(static_cast<std::int32_t>(extent));
  return ops + "t";
}

std::string pickled_ndarray(const io::NdArray& array) {
  const std::string descr = io::numpy_descr(array.dtype);  // "<f4": byte order, then code
  return ndarray_ops(shape_tuple(array.shape), dtype(descr.substr(1), descr.substr(0, 1)),
                     array.fortran_order, bytes_of(array.data));
}

// A dense (rows, columns) array as scipy's csc_matrix of float64, nonzeros by column.
std::string pickled_csc(const io::NdArray& array) {
  const std::int64_t rows = array.shape.at(0), columns = array.shape.at(1);
  const std::vector<double> values = io::to_c_order<double>(array, "csc");
  std::vector<double> data;
  std::vector<std::int32_t> indices, indptr{0};
  for (std::int64_t c = 0; c < columns; ++c) {
    for (std::int64_t r = 0; r < rows; ++r)
      if (values[r * columns + c] != 0.0) {
        data.push_back(values[r * columns + c]);
        indices.push_back(static_cast<std::int32_t>(r));
      }
    indptr.push_back(static_cast<std::int32_t>(data.size()));
  }
  const auto vector_ops = [](std::size_t n, std::string_view code, std::string_view bytes) {
    return ndarray_ops(shape_tuple({static_cast<std::int64_t>(n)}), dtype(code), false, bytes);
  };
  return sparse_ops("csc", short_binstring("_shape") + shape_tuple({rows, columns}),
                    vector_ops(data.size(), "f8", bytes_of(data)),
                    vector_ops(indices.size(), "i4", bytes_of(indices)),
                    vector_ops(indptr.size(), "i4", bytes_of(indptr)));
}

void write_model_pickle(const io::NpzArrays& arrays, const std::filesystem::path& path) {
  std::string ops = proto(2) + "}" + "(";
  for (const auto& [key, array] : arrays) {
    if (array.dtype == io::DType::kUnicode) continue;
    ops +=
        short_binstring(key) + (key == "J_regressor" ? pickled_csc(array) : pickled_ndarray(array));
  }
  write_bytes(path, ops + "u" + ".");
}

}  // namespace

void write_official_arrays(const io::NpzArrays& arrays, const std::filesystem::path& path) {
  if (path.extension() == ".pkl")
    write_model_pickle(arrays, path);
  else
    io::write_npz(path, arrays, io::NpzCompression::kStored);
}

void write_official_model(const body::Model& model, const std::filesystem::path& path) {
  io::NpzArrays arrays = body::model_file_arrays(model);
  arrays.erase("joint_names");
  write_official_arrays(arrays, path);
}

}  // namespace smplsynth::testing
