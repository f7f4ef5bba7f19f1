#include "smplsynth/transfer/dataset_transfer.hpp"

#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/version.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "smplsynth/transfer/metrics.hpp"

namespace smplsynth::transfer {
namespace {

namespace h5 = io::hdf5;
using body::RowMatrixXf;
using dataset::Role;
template <class T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IndexBlock = RowMatrix<std::int32_t>;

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

// B meshes in stored vertex order (B×3V) → model vertex order: stored vertex k of mesh b is model
// vertex permutation(b, k) (dataset/samples.hpp). `first` is mesh 0's sample, for messages.
void to_model_order(const RowMatrixXf& stored, const IndexBlock& permutation,
                    const DatasetSplit& split, std::int64_t first, RowMatrixXf& model) {
  const Eigen::Index V = permutation.cols();
  model.resize(stored.rows(), stored.cols());
  for (Eigen::Index b = 0; b < stored.rows(); ++b)
    for (Eigen::Index k = 0; k < V; ++k) {
      const std::int32_t m = permutation(b, k);
      if (m < 0 || m >= V)
        fail(split.reader.path().string(), split.name + "/identity/permutation: sample " +
                                               std::to_string(first + b) + " names vertex " +
                                               std::to_string(m) + " (expected 0.." +
                                               std::to_string(V - 1) + ")");
      model.block(b, 3 * m, 1, 3) = stored.block(b, 3 * k, 1, 3);
    }
}

void write_attributes(h5::Group& root, const DatasetSplit& split, const NptNetwork& network,
                      const SplitTransferRequest& request, std::int64_t N) {
  root.set_attribute("format", kPredictionsFormat);
  root.set_attribute("format_version", kPredictionsFormatVersion);
  root.set_attribute("generator", generator_name());
  root.set_attribute("dataset", split.dir.string());
  root.set_attribute("split", split.name);
  root.set_attribute("dataset_plan", split.reader.plan_json());
  root.set_attribute("num_samples", N);
  root.set_attribute("weights", request.weights_name);
  root.set_attribute("weights_sha256", request.weights_sha256);
  root.set_attribute("variant", to_string(network.variant()));
  root.set_attribute("widths", network.widths().to_string());
}

}  // namespace

DatasetSplit open_dataset_split(const std::filesystem::path& dir, std::string_view split) {
  const std::filesystem::path index = dir / dataset::kIndexName;
  std::error_code error;
  if (!std::filesystem::is_regular_file(index, error))
    fail(dir.string(), "no " + std::string(dataset::kIndexName) +
                           ": expected a complete dataset made by `smplsynth generate` with "
                           "--layout h5");
  // The plan knows every split (and says "did you mean"); the index only those with triplets.
  dataset::ShardReader top(index);
  const dataset::Plan plan = dataset::plan_from_json(top.plan_json(), index.string());
  std::int64_t triplets = 0;
  try {
    triplets = plan.split(split).triplets;
  } catch (const Error& e) {
    fail(index.string(), e.what());  // "dir/dataset.h5: tarin: unknown split (...)"
  }
  if (triplets == 0 || !top.root().has(split))
    fail(index.string(), "split '" + std::string(split) + "' has no triplets");
  return {dir, std::string(split), dataset::ShardReader(index, split)};
}

SplitTransferResult transfer_split(NptNetwork& network, const DatasetSplit& split,
                                   const SplitTransferRequest& request) {
  SMPLSYNTH_CHECK(request.batch >= 1);
  const dataset::ShardReader& reader = split.reader;
  const std::int64_t N = reader.num_samples(), V = reader.vertex_count();
  const bool shuffled = reader.has(Role::kIdentity, "permutation");
  const std::vector<std::int32_t> faces = reader.faces();

  SplitTransferResult result;
  result.triplets = N;
  io::write_then_publish(request.out, [&](const std::filesystem::path& partial) {
    h5::File file = h5::File::create(partial);
    {
      // 1. The schema: attributes, faces, and the per-triplet datasets, empty.
      h5::Group root = file.root();
      write_attributes(root, split, network, request, N);
      const std::vector<std::int64_t> face_shape{static_cast<std::int64_t>(faces.size() / 3), 3};
      root.create_dataset("faces", io::DType::kInt32, face_shape).write_rows(0, std::span(faces));
      const std::vector<std::int64_t> vertex_shape{N, V, 3}, pmd_shape{N}, triplet_shape{N, 4};
      h5::Dataset vertices =
          root.create_dataset("vertices", io::DType::kFloat32, vertex_shape, {.chunk = {1, V, 3}});
      h5::Dataset pmd_set = root.create_dataset("pmd", io::DType::kFloat64, pmd_shape);
      pmd_set.set_attribute("unit", "m^2");
      h5::Dataset triplet = root.create_dataset("triplet", io::DType::kInt32, triplet_shape);

      // 2. Batch by batch: read, run, score, undo the identity's permutation, write.
      RowMatrixXf predicted, model_order;
      double pmd_sum = 0.0;
      for (std::int64_t first = 0; first < N; first += request.batch) {
        const std::int64_t count = std::min<std::int64_t>(request.batch, N - first);
        const RowMatrixXf identity =
            read_block<float>(split, Role::kIdentity, "vertices", first, count);
        const RowMatrixXf pose = read_block<float>(split, Role::kPose, "vertices", first, count);
        const RowMatrixXf target =
            read_block<float>(split, Role::kTarget, "vertices", first, count);
        network.run(identity, pose, predicted);

        std::vector<double> pmd_values(static_cast<std::size_t>(count));
        for (std::int64_t b = 0; b < count; ++b) {
          const Eigen::Map<const RowMatrixXf> p(predicted.row(b).data(), V, 3);
          const Eigen::Map<const RowMatrixXf> t(target.row(b).data(), V, 3);
          pmd_values[static_cast<std::size_t>(b)] = pmd(p, t);
          pmd_sum += pmd_values[static_cast<std::size_t>(b)];
        }
        if (shuffled)
          to_model_order(
              predicted,
              read_block<std::int32_t>(split, Role::kIdentity, "permutation", first, count), split,
              first, model_order);
        const RowMatrixXf& out = shuffled ? model_order : predicted;
        vertices.write_rows(first, std::span<const float>(out.data(), out.size()));
        pmd_set.write_rows(first, std::span<const double>(pmd_values));

        IndexBlock triplets(count, 4);
        triplets << read_block<std::int32_t>(split, Role::kIdentity, "index", first, count),
            read_block<std::int32_t>(split, Role::kPose, "index", first, count);
        triplet.write_rows(first, std::span<const std::int32_t>(triplets.data(), triplets.size()));
        if (request.progress) request.progress(count);
      }
      result.pmd_mean = N > 0 ? pmd_sum / static_cast<double>(N) : 0.0;
      root.set_attribute("pmd_mean", result.pmd_mean);
    }
    file.close();  // reports write errors (a full disk) before the file gets its name
  });
  return result;
}

}  // namespace smplsynth::transfer
