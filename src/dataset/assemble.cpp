#include "smplsynth/dataset/assemble.hpp"

#include <algorithm>
#include <optional>

#include "piece_records.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/index_file.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/dataset/shard_writer.hpp"

namespace smplsynth::dataset {
namespace {

namespace fs = std::filesystem;

const ShardRecord* record_of(const Manifest& recorded, const std::string& file) {
  const auto it = std::find_if(recorded.shards.begin(), recorded.shards.end(),
                               [&](const ShardRecord& r) { return r.file == file; });
  return it == recorded.shards.end() ? nullptr : &*it;
}

// The record of `span`'s shard, checked against the file on disk.
ShardRecord checked_shard(const fs::path& dir, const Manifest& recorded, const ShardSpan& span,
                          std::size_t number, std::size_t of) {
  const fs::path path = dir / span.file;
  const auto refuse = [&](const std::string& what, const std::string& remedy) {
    fail(path.string(), what + " (shard " + std::to_string(number) + " of the plan's " +
                            std::to_string(of) + "): " + remedy + "; no manifest written");
  };
  const ShardRecord* record = record_of(recorded, span.file);
  std::error_code error;
  if (record == nullptr || !fs::is_regular_file(path, error))
    refuse("missing", "run the piece whose `shard_range` holds it");
  if (record->first_sample != span.first_sample || record->num_samples != span.count)
    refuse("recorded with other samples than the plan's", "run its piece again");
  if (static_cast<std::int64_t>(fs::file_size(path)) != record->bytes ||
      sha256_file(path) != record->sha256)
    refuse("size or SHA-256 differs from its piece's record", "run its piece again with `resume`");
  return *record;
}

}  // namespace

void finish_dataset(const fs::path& dir, Manifest manifest) {
  write_index_file(dir, manifest);
  manifest.complete = true;
  write_manifest(dir / kManifestName, manifest);
  remove_piece_records(dir);
}

AssembleResult assemble_dataset(const fs::path& dir) {
  const std::optional<Manifest> recorded = read_recorded_dataset(dir);
  if (!recorded)
    fail(dir.string(), "holds neither manifest.json nor " + std::string(kPiecesFolder) +
                           "/ records: expected the folder of a job of pieces (`shard_range`)");
  if (recorded->layout != Layout::kH5)
    fail(dir.string(), "layout " + std::string(to_string(recorded->layout)) +
                           ": only the h5 layout is made in pieces");
  const Plan plan = plan_from_json(recorded->plan_json, dir.string());
  const std::vector<ShardSpan> spans = plan_shards(plan);
  Manifest manifest = *recorded;
  manifest.shards.clear();
  AssembleResult result;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    manifest.shards.push_back(checked_shard(dir, *recorded, spans[k], k, spans.size()));
    result.samples += spans[k].count;
    result.bytes += manifest.shards.back().bytes;
  }
  result.shards = static_cast<std::int64_t>(spans.size());
  finish_dataset(dir, manifest);
  return result;
}

}  // namespace smplsynth::dataset
