// Writing one shard file (docs/format.md) safely: it is built as NAME.partial and renamed to NAME
// only once complete and on disk, so a file with the final name is always a whole shard.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "smplsynth/body/model.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/samples.hpp"

namespace smplsynth::dataset {

// A shard's place in its split: shard `index` holds samples [first_sample, first_sample + count).
struct ShardSpan {
  const SplitPlan* split = nullptr;
  std::int64_t index = 0;
  std::int64_t first_sample = 0;
  std::int64_t count = 0;
  std::string file;  // relative to the dataset folder: "train/shard-00000.h5"
};
// Every shard of the plan, split by split, each split cut into plan.shard_size pieces.
std::vector<ShardSpan> plan_shards(const Plan& plan);

class ShardWriter {
 public:
  // Creates `path`.partial with the schema (attributes, faces, empty datasets) for `span`.
  // maker gives the sizes (V, J, K); faces are the model's.
  ShardWriter(const std::filesystem::path& path, const Plan& plan, const ShardSpan& span,
              const SampleMaker& maker, const FaceMatrix& faces);
  ~ShardWriter();  // removes the .partial file unless commit() succeeded
  ShardWriter(const ShardWriter&) = delete;
  ShardWriter& operator=(const ShardWriter&) = delete;

  // Writes the block's samples (which must lie inside the span) into their rows.
  void write(const SampleBlock& block);
  // Closes the HDF5 file (every write done; Error on a write failure such as a full disk).
  void close();
  // close() if needed, then flushes the file to disk (fsync) and renames it to `path`; returns
  // its SHA-256. Error naming the file on any failure, and the .partial is removed.
  std::string commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace smplsynth::dataset
