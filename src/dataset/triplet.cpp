#include "smplsynth/dataset/triplet.hpp"

#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"

namespace smplsynth::dataset {
namespace {

// Mesh `role` of sample `row`, V×3 in model order.
body::RowMatrixXf model_order_mesh(const ShardReader& reader, Role role, Role permutation_role,
                                   std::int64_t row) {
  const std::int64_t V = reader.vertex_count();
  const std::vector<float> stored = reader.vertices(role, row);
  const Eigen::Map<const body::RowMatrixXf> stored_rows(stored.data(), V, 3);
  if (!reader.has(permutation_role, "permutation")) return stored_rows;

  const std::vector<std::int32_t> permutation = io::to_c_order<std::int32_t>(
      reader.read(permutation_role, "permutation", row, 1), reader.path().string());
  body::RowMatrixXf model(V, 3);
  for (std::int64_t k = 0; k < V; ++k) {
    const std::int32_t m = permutation[std::size_t(k)];
    if (m < 0 || m >= V)
      fail(reader.path().string(), std::string(role_name(permutation_role)) +
                                       "/permutation: sample " + std::to_string(row) +
                                       " names vertex " + std::to_string(m) + ", expected [0, " +
                                       std::to_string(V) + ")");
    model.row(m) = stored_rows.row(k);
  }
  return model;
}

}  // namespace

Triplet read_triplet(const ShardReader& reader, std::int64_t row) {
  if (row < 0 || row >= reader.num_samples())
    fail(reader.path().string(), "sample " + std::to_string(row) +
                                     " does not exist; expected [0, " +
                                     std::to_string(reader.num_samples()) + ")");
  Triplet triplet;
  triplet.identity = model_order_mesh(reader, Role::kIdentity, Role::kIdentity, row);
  triplet.pose = model_order_mesh(reader, Role::kPose, Role::kPose, row);
  triplet.target = model_order_mesh(reader, Role::kTarget, Role::kIdentity, row);
  const std::vector<std::int32_t> faces = reader.faces();
  triplet.faces =
      Eigen::Map<const body::FaceMatrix>(faces.data(), Eigen::Index(faces.size() / 3), 3);
  return triplet;
}

}  // namespace smplsynth::dataset
