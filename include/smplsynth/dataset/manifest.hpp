// DIR/manifest.json (docs/format.md): the plan, the splits, and every shard with its size and
// SHA-256. Written when generation starts (complete = false), after every shard, and at the end.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/dataset/layout.hpp"

namespace smplsynth::dataset {

struct ShardRecord {
  std::string file;  // relative to the dataset folder
  std::string split;
  std::int64_t index = 0;
  std::int64_t first_sample = 0;
  std::int64_t num_samples = 0;
  std::int64_t bytes = 0;
  std::string sha256;
};

struct Manifest {
  bool complete = false;
  std::string generator;
  std::string command;              // the plan's command
  std::string plan_json;            // plan_json(plan)
  Layout layout = Layout::kH5;
  std::vector<ShardRecord> shards;  // h5 layout: in plan order; a mesh tree: none
  std::int64_t files = 0;           // a mesh tree (npt-obj, ply-tree): the mesh files written
  // With plan.reject_intersecting: per pose source, the draws made again (samples.hpp).
  std::vector<std::int64_t> poses_redrawn;
};

// The manifest as JSON (the plan embedded as an object, splits summarised from the shards).
std::string manifest_json(const Manifest& manifest);
// Error naming the file and the key when it is not a smplsynth manifest of a known version.
Manifest read_manifest(const std::filesystem::path& path);
// The same for a manifest's text; `where` names it in errors. The plan is kept as text: check it
// with plan_from_json.
Manifest parse_manifest(std::string_view text, const std::string& where);
// Atomic: the old manifest stays whole until the new one has replaced it.
void write_manifest(const std::filesystem::path& path, const Manifest& manifest);

}  // namespace smplsynth::dataset
