#include "triplet_block.hpp"

#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/transfer/metrics.hpp"

namespace smplsynth::transfer {
namespace {

using dataset::Role;
template <class T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Rows [first, first + count) of <role>/<name> as a count×(row size) matrix of T.
template <class T>
RowMatrix<T> read_block(const DatasetSplit& split, Role role, std::string_view name,
                        std::int64_t first, std::int64_t count) {
  const io::NdArray array = split.reader.read(role, name, first, count);
  std::vector<T> values =
      io::to_c_order<T>(array, split.reader.path().string() + ": " + split.name + "/" +
                                   std::string(dataset::role_name(role)) + "/" + std::string(name));
  const auto cols = static_cast<Eigen::Index>(values.size() / static_cast<std::size_t>(count));
  return Eigen::Map<RowMatrix<T>>(values.data(), count, cols);
}

}  // namespace

TripletBlock read_triplets(const DatasetSplit& split, std::int64_t first, std::int64_t count) {
  TripletBlock block;
  block.identity = read_block<float>(split, Role::kIdentity, "vertices", first, count);
  block.pose = read_block<float>(split, Role::kPose, "vertices", first, count);
  block.target = read_block<float>(split, Role::kTarget, "vertices", first, count);
  block.triplet.resize(count, 4);
  block.triplet << read_block<std::int32_t>(split, Role::kIdentity, "index", first, count),
      read_block<std::int32_t>(split, Role::kPose, "index", first, count);
  return block;
}

IndexBlock read_permutation(const DatasetSplit& split, Role role, std::int64_t first,
                            std::int64_t count) {
  IndexBlock permutation = read_block<std::int32_t>(split, role, "permutation", first, count);
  const Eigen::Index V = permutation.cols();
  for (Eigen::Index b = 0; b < permutation.rows(); ++b)
    for (Eigen::Index k = 0; k < V; ++k)
      if (permutation(b, k) < 0 || permutation(b, k) >= V)
        fail(split.reader.path().string(),
             split.name + "/" + std::string(dataset::role_name(role)) + "/permutation: sample " +
                 std::to_string(first + b) + " names vertex " + std::to_string(permutation(b, k)) +
                 " (expected 0.." + std::to_string(V - 1) + ")");
  return permutation;
}

void gather_vertices(const body::RowMatrixXf& meshes, const IndexBlock& order,
                     body::RowMatrixXf& out) {
  SMPLSYNTH_CHECK(order.rows() == meshes.rows() && 3 * order.cols() == meshes.cols());
  out.resize(meshes.rows(), meshes.cols());
  for (Eigen::Index b = 0; b < meshes.rows(); ++b)
    for (Eigen::Index k = 0; k < order.cols(); ++k)
      out.block<1, 3>(b, 3 * k) = meshes.block<1, 3>(b, 3 * order(b, k));
}

void scatter_vertices(const body::RowMatrixXf& meshes, const IndexBlock& order,
                      body::RowMatrixXf& out) {
  SMPLSYNTH_CHECK(order.rows() == meshes.rows() && 3 * order.cols() == meshes.cols());
  out.resize(meshes.rows(), meshes.cols());
  for (Eigen::Index b = 0; b < meshes.rows(); ++b)
    for (Eigen::Index k = 0; k < order.cols(); ++k)
      out.block<1, 3>(b, 3 * order(b, k)) = meshes.block<1, 3>(b, 3 * k);
}

std::vector<double> pmd_per_row(const body::RowMatrixXf& prediction,
                                const body::RowMatrixXf& target) {
  SMPLSYNTH_CHECK(prediction.rows() == target.rows() && prediction.cols() == target.cols());
  const Eigen::Index V = prediction.cols() / 3;
  std::vector<double> values(static_cast<std::size_t>(prediction.rows()));
  for (Eigen::Index b = 0; b < prediction.rows(); ++b)
    values[static_cast<std::size_t>(b)] =
        pmd(Eigen::Map<const body::RowMatrixXf>(prediction.row(b).data(), V, 3),
            Eigen::Map<const body::RowMatrixXf>(target.row(b).data(), V, 3));
  return values;
}

}  // namespace smplsynth::transfer
