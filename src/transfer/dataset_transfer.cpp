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
using dataset::DatasetSplit;
using dataset::Role;
using dataset::scatter_vertices;
using dataset::TripletBlock;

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
        const TripletBlock block = read_triplets(split, first, count);
        network.run(block.identity, block.pose, predicted);

        const std::vector<double> pmd_values = pmd_per_row(predicted, block.target);
        for (const double value : pmd_values)
          pmd_sum += value;
        if (shuffled)
          scatter_vertices(predicted, read_permutation(split, Role::kIdentity, first, count),
                           model_order);
        const RowMatrixXf& out = shuffled ? model_order : predicted;
        vertices.write_rows(first, std::span<const float>(out.data(), out.size()));
        pmd_set.write_rows(first, std::span<const double>(pmd_values));

        triplet.write_rows(
            first, std::span<const std::int32_t>(block.triplet.data(), block.triplet.size()));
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
