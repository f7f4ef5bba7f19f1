// Small datasets of the tiny model (tests/data/tiny_model.npz), generated into a test's scratch
// folder for the tests of the modules that read datasets.
#pragma once

#include <cstdint>
#include <filesystem>

#include "smplsynth/dataset/plan.hpp"

namespace smplsynth::testing {

struct TinyDataset {
  std::int64_t triplets = 5;    // train triplets
  std::int64_t shard_size = 2;  // several shards, so that the index joins them
  std::uint64_t seed = 5;
  bool shuffle_vertices = false;
};

// The plan of 3 identities × 4 poses with `shape`'s train split, bound to the tiny model.
dataset::Plan tiny_plan(const TinyDataset& shape);

// Generates `plan` with the tiny model into `dir` (layout h5).
void generate_tiny(const dataset::Plan& plan, const std::filesystem::path& dir);

}  // namespace smplsynth::testing
