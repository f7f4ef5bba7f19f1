#include "piece_records.hpp"

#include <algorithm>
#include <cstdio>

#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/schema.hpp"

namespace smplsynth::dataset {
namespace {

namespace fs = std::filesystem;

// The piece records in name order, so that the merged view does not depend on the directory's.
std::vector<fs::path> piece_record_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir / kPiecesFolder, error))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

void add_new_shards(Manifest& into, const Manifest& from) {
  for (const ShardRecord& shard : from.shards) {
    const bool known = std::any_of(into.shards.begin(), into.shards.end(),
                                   [&](const ShardRecord& r) { return r.file == shard.file; });
    if (!known) into.shards.push_back(shard);
  }
}

}  // namespace

fs::path piece_record_path(const fs::path& dir, const ShardRange& range) {
  char name[64];
  std::snprintf(name, sizeof name, "shards-%05lld-%05lld.json", static_cast<long long>(range.first),
                static_cast<long long>(range.last));
  return dir / kPiecesFolder / name;
}

std::optional<Manifest> read_recorded_dataset(const fs::path& dir) {
  std::optional<Manifest> dataset;
  std::error_code error;
  if (fs::exists(dir / kManifestName, error)) dataset = read_manifest(dir / kManifestName);
  for (const fs::path& file : piece_record_files(dir)) {
    const Manifest piece = read_manifest(file);
    if (!dataset) {
      dataset = piece;
      continue;
    }
    if (piece.plan_json != dataset->plan_json)
      fail(file.string(), "a piece of another plan than the rest of the folder (remove the " +
                              std::string(kPiecesFolder) + " folder's stale records)");
    add_new_shards(*dataset, piece);
  }
  return dataset;
}

void remove_piece_records(const fs::path& dir) {
  std::error_code ignored;
  fs::remove_all(dir / kPiecesFolder, ignored);
}

}  // namespace smplsynth::dataset
