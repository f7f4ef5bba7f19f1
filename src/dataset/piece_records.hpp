// What a dataset folder records about its shards: DIR/manifest.json, and the records of the
// pieces of a scaled-out run (docs/scale-out.md). Each piece (a --shard-range run or an MPI rank)
// writes only DIR/pieces/shards-A-B.json, a manifest (complete = false) of the shards it has
// made, so that concurrent pieces never write the same file. The pieces folder is removed once
// manifest.json is complete.
#pragma once
#include <filesystem>
#include <optional>
#include <string_view>

#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/shard_range.hpp"

namespace smplsynth::dataset {

inline constexpr std::string_view kPiecesFolder = "pieces";

// DIR/pieces/shards-A-B.json for the piece writing `range`.
std::filesystem::path piece_record_path(const std::filesystem::path& dir, const ShardRange& range);

// The folder's dataset: manifest.json's (or else the first piece's) plan and header, with the
// shards that manifest.json and every piece record list (each file once). nullopt when there is
// neither. Error naming the file when one is unreadable or a piece holds another plan.
std::optional<Manifest> read_recorded_dataset(const std::filesystem::path& dir);

// Removes DIR/pieces (once manifest.json is complete, or with --force).
void remove_piece_records(const std::filesystem::path& dir);

}  // namespace smplsynth::dataset
