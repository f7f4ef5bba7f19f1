// The last step of making a dataset (docs/format.md, docs/scale-out.md): once every shard is
// on disk, write DIR/dataset.h5 over them and the complete DIR/manifest.json. A single run does
// it itself, MPI rank 0 does it after gathering the other ranks' checksums, and
// `smplsynth manifest DIR` does it after the pieces of a job array.
#pragma once
#include <cstdint>
#include <filesystem>

#include "smplsynth/dataset/manifest.hpp"

namespace smplsynth::dataset {

// `manifest` lists every shard of its plan, in plan order. Writes dataset.h5, then manifest.json
// with complete = true, then removes the pieces' records (they are superseded).
void finish_dataset(const std::filesystem::path& dir, Manifest manifest);

struct AssembleResult {
  std::int64_t shards = 0;
  std::int64_t samples = 0;
  std::int64_t bytes = 0;
};

// For a folder whose pieces have all finished: takes the plan and the shard records from the
// pieces' records (and manifest.json, if any), checks that every shard of the plan is on disk with
// the recorded size and SHA-256, and finishes the dataset. Error naming the first missing or
// changed shard (or the folder, when it records no dataset); then nothing is written.
AssembleResult assemble_dataset(const std::filesystem::path& dir);

}  // namespace smplsynth::dataset
