// Generating a planned dataset into a folder, crash-safely and resumably (docs/format.md).
#pragma once
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/dataset/communicator.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/shard_range.hpp"

namespace smplsynth::dataset {

struct GenerateOptions {
  std::filesystem::path out;
  // Keep the complete shards of an interrupted run of the same plan whose SHA-256 still
  // matches the manifest, and make the rest.
  bool resume = false;
  // Replace a dataset of another plan (its known files only; other files are left alone).
  bool force = false;
  // When set (by SIGINT), stop after the shard being written and return.
  const std::atomic<bool>* stop = nullptr;
  // A piece of a job array (docs/scale-out.md): make only these shards (numbered in
  // plan_shards order) and record them in DIR/pieces/; `smplsynth manifest` finishes the dataset.
  std::optional<ShardRange> shard_range;
  // The ranks of an MPI job (docs/scale-out.md), or null for one process. With more than one,
  // rank r makes piece_of(shards, r, size), and rank 0 gathers the checksums and writes
  // manifest.json and dataset.h5 once every rank has finished.
  Communicator* ranks = nullptr;
  // Called with the number of samples (h5: triplets, npt-obj: meshes) just finished.
  std::function<void(std::int64_t)> progress;
};

struct GenerateResult {
  std::int64_t total = 0;    // samples the plan asks for (h5: triplets; npt-obj: meshes)
  std::int64_t written = 0;  // made by this run
  std::int64_t kept = 0;     // kept from an earlier run (--resume)
  std::int64_t bytes = 0;    // bytes written by this run
  bool interrupted = false;  // stopped early; the manifest says complete = false
  // With plan.reject_intersecting: per pose source, the draws made again (also in the manifest).
  std::vector<std::int64_t> poses_redrawn;
};

// Makes the dataset of `plan` (whose model fields describe `model`) in options.out.
// An existing folder must be empty, or hold a manifest of the same plan with --resume, or
// --force must be given; otherwise Error naming the folder and what differs.
// Errors (an unwritable folder, a full disk) leave no file with a final name that is incomplete.
// With ranks, a failure on any rank is an Error on rank 0 naming the rank and its reason, and
// no manifest.json is written; result then counts the whole job on rank 0, the rank's own
// shards elsewhere.
GenerateResult generate_dataset(const Plan& plan, const body::Model& model,
                                const GenerateOptions& options);

}  // namespace smplsynth::dataset
