#include "smplsynth/body/smal_data.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/numpy_pickle.hpp"
#include "smplsynth/io/pickle.hpp"

namespace smplsynth::body {
namespace {

// The betas array at `ref` (`where`: the file and key) as an N×K matrix: 2-d, numeric, and finite
// as float32 (a float64 past float32's range would make infinite vertices).
RowMatrixXf betas_array(const io::PickleGraph& graph, io::PickleRef ref, const std::string& where) {
  const std::optional<io::NdArray> array = io::decode_ndarray(graph, ref, where);
  if (!array)
    fail(where, "expected a numpy array of betas, got " +
                    (graph.class_name(ref).empty() ? std::string(io::to_string(graph.at(ref).kind))
                                                   : std::string(graph.class_name(ref))));
  if (array->shape.size() != 2 || array->shape[0] < 1 || array->shape[1] < 1)
    fail(where, "expected a 2-d array (N,K) of betas, one row each, got " + array->shape_string());
  if (array->dtype == io::DType::kUnicode || array->dtype == io::DType::kBool)
    fail(where, "expected numbers, got an array of " + std::string(io::to_string(array->dtype)));
  const std::vector<double> values = io::to_c_order<double>(*array, where);
  const Eigen::Index rows = array->shape[0], cols = array->shape[1];
  for (Eigen::Index k = 0; k < rows * cols; ++k)
    if (!(std::abs(values[static_cast<std::size_t>(k)]) <= std::numeric_limits<float>::max()))
      fail(where, "row " + std::to_string(k / cols) + ", column " + std::to_string(k % cols) +
                      ": expected a finite float32 number, got " +
                      std::to_string(values[static_cast<std::size_t>(k)]));
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
             values.data(), rows, cols)
      .cast<float>();
}

}  // namespace

AnimalIdentities parse_smal_data(std::span<const std::byte> bytes, std::string_view where) {
  const std::string source(where);
  const io::PickleGraph graph = io::unpickle(bytes, io::smpl_pickle_policy(), source);
  if (graph.at(graph.root()).kind != io::PickleKind::kDict)
    fail(source,
         "expected a pickled dict (SMAL's data file: toys_betas, cluster_means, ...), got " +
             graph.describe(graph.root()));
  const std::optional<io::PickleRef> toys = graph.find(graph.root(), "toys_betas");
  if (!toys) {
    std::string keys;
    for (const std::string& key : graph.string_keys(graph.root()))
      keys.append(keys.empty() ? "" : ", ").append(key);
    fail(join_context(source, "toys_betas"),
         "missing: expected SMAL's toys as an (N,K) array under this key, the file has " +
             (keys.empty() ? std::string("no string keys") : "the keys " + keys));
  }
  AnimalIdentities identities;
  identities.toys_betas = betas_array(graph, *toys, join_context(source, "toys_betas"));
  const Eigen::Index K = identities.toys_betas.cols();
  identities.cluster_means.resize(0, K);
  if (const auto means = graph.find(graph.root(), "cluster_means")) {
    const std::string at = join_context(source, "cluster_means");
    identities.cluster_means = betas_array(graph, *means, at);
    if (identities.cluster_means.cols() != K)
      fail(at, "expected (M," + std::to_string(K) + "), as many betas as toys_betas has, got (" +
                   std::to_string(identities.cluster_means.rows()) + "," +
                   std::to_string(identities.cluster_means.cols()) + ")");
  }
  return identities;
}

AnimalIdentities read_smal_data(const std::filesystem::path& path) {
  const std::vector<std::byte> bytes = io::read_file_bytes(path);
  return parse_smal_data(bytes, path.string());
}

}  // namespace smplsynth::body
