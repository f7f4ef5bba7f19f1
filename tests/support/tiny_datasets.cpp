#include "support/tiny_datasets.hpp"

#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/generate.hpp"
#include "support/test_data.hpp"

namespace smplsynth::testing {

dataset::Plan tiny_plan(const TinyDataset& shape) {
  dataset::PlanRequest request;
  request.identities = 3;
  request.poses = 4;
  request.triplets = shape.triplets;
  request.shard_size = shape.shard_size;
  request.seed = shape.seed;
  request.shuffle_vertices = shape.shuffle_vertices;
  dataset::Plan plan = dataset::make_plan(request);
  plan.model_sha256 = sha256_file(data_path("tiny_model.npz"));
  return plan;
}

void generate_tiny(const dataset::Plan& plan, const std::filesystem::path& dir) {
  dataset::GenerateOptions options;
  options.out = dir;
  dataset::generate_dataset(plan, body::load_model(data_path("tiny_model.npz")), options);
}

}  // namespace smplsynth::testing
