#include "smplsynth/dataset/manifest.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "json_integer.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::dataset {
namespace {
using Json = nlohmann::ordered_json;
}  // namespace

std::string manifest_json(const Manifest& manifest) {
  Json json;
  json["format"] = kManifestFormat;
  json["format_version"] = kManifestFormatVersion;
  json["generator"] = manifest.generator;
  json["complete"] = manifest.complete;
  json["layout"] = to_string(manifest.layout);
  json["command"] = manifest.command;
  // Splits in plan order, with the samples and shards present.
  const Json plan = Json::parse(manifest.plan_json);
  json["splits"] = Json::array();
  for (const Json& split : plan.at("splits")) {
    std::int64_t samples = 0, shards = 0;
    for (const ShardRecord& shard : manifest.shards) {
      if (shard.split != split.at("name").get<std::string>()) continue;
      samples += shard.num_samples;
      ++shards;
    }
    json["splits"].push_back({{"name", split.at("name")},
                              {"num_samples", samples},
                              {"planned_samples", split.at("triplets")},
                              {"num_shards", shards}});
  }
  json["shards"] = Json::array();
  for (const ShardRecord& shard : manifest.shards) {
    json["shards"].push_back({{"file", shard.file},
                              {"split", shard.split},
                              {"index", shard.index},
                              {"first_sample", shard.first_sample},
                              {"num_samples", shard.num_samples},
                              {"bytes", shard.bytes},
                              {"sha256", shard.sha256}});
  }
  if (is_mesh_tree(manifest.layout)) json["files"] = manifest.files;
  if (!manifest.poses_redrawn.empty()) {
    // The rejection rate of each table: draws made again per pose it supplies.
    json["pose_rejections"] = Json::array();
    const auto sources = plan.at("ranges");
    for (std::size_t k = 0; k < manifest.poses_redrawn.size() && k < sources.size(); ++k) {
      const std::int64_t poses = sources[k].at("count").get<std::int64_t>();
      const std::int64_t redrawn = manifest.poses_redrawn[k];
      json["pose_rejections"].push_back(
          {{"name", sources[k].at("name")},
           {"poses", poses},
           {"redrawn", redrawn},
           {"rate", poses + redrawn > 0 ? double(redrawn) / double(poses + redrawn) : 0.0}});
    }
  }
  if (manifest.layout == Layout::kH5) json["index"] = kIndexName;
  json["plan"] = plan;
  return json.dump(2) + "\n";
}

namespace {

// A shard record names only a file smplsynth writes (--force deletes the files a manifest lists),
// and holds sizes that can be true.
void check_record(const ShardRecord& record, const std::string& where) {
  const std::string at = where + ": shards: " + record.file;
  if (!is_safe_split_name(record.split) || record.index < 0 ||
      record.file != shard_file_name(record.split, record.index))
    fail(at, "expected a shard name of the form SPLIT/shard-NNNNN.h5 matching its split and index");
  if (record.first_sample < 0 || record.num_samples < 1 || record.bytes < 0)
    fail(at, "first_sample, num_samples and bytes must be counts (num_samples at least 1)");
  if (record.sha256.size() != 64 ||
      !std::all_of(record.sha256.begin(), record.sha256.end(),
                   [](char c) { return std::isdigit(c) || (c >= 'a' && c <= 'f'); }))
    fail(at, "sha256: expected 64 lowercase hexadecimal digits");
}

}  // namespace

Manifest read_manifest(const std::filesystem::path& path) {
  const std::vector<std::byte> bytes = io::read_file_bytes(path);
  return parse_manifest(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                        path.string());
}

Manifest parse_manifest(std::string_view text, const std::string& where) {
  const Json json = Json::parse(text, nullptr, false);
  if (json.is_discarded() || !json.is_object()) fail(where, "not JSON (expected a manifest)");
  std::string key;
  try {
    const auto field = [&](const char* name) -> const Json& {
      key = name;
      return json.at(name);
    };
    if (field("format").get<std::string>() != kManifestFormat)
      fail(where, "format: expected \"" + std::string(kManifestFormat) + "\"");
    if (json_integer<std::int64_t>(field("format_version")) != kManifestFormatVersion)
      fail(where, "format_version: expected " + std::to_string(kManifestFormatVersion) +
                      " (made by a newer smplsynth?)");
    Manifest manifest;
    manifest.generator = field("generator").get<std::string>();
    manifest.complete = field("complete").get<bool>();
    manifest.layout = parse_layout(field("layout").get<std::string>(), join_context(where, "layout"));
    manifest.command = field("command").get<std::string>();
    manifest.plan_json = field("plan").dump(2);
    for (const Json& shard : field("shards")) {
      manifest.shards.push_back(
          {shard.at("file").get<std::string>(), shard.at("split").get<std::string>(),
           json_integer<std::int64_t>(shard.at("index")),
           json_integer<std::int64_t>(shard.at("first_sample")),
           json_integer<std::int64_t>(shard.at("num_samples")),
           json_integer<std::int64_t>(shard.at("bytes")), shard.at("sha256").get<std::string>()});
      check_record(manifest.shards.back(), where);
    }
    if (json.contains("files")) manifest.files = json_integer<std::int64_t>(json.at("files"));
    if (json.contains("pose_rejections"))
      for (const Json& source : json.at("pose_rejections"))
        manifest.poses_redrawn.push_back(json_integer<std::int64_t>(source.at("redrawn")));
    return manifest;
  } catch (const nlohmann::json::exception& error) {
    fail(where, key + ": " + error.what());
  }
}

void write_manifest(const std::filesystem::path& path, const Manifest& manifest) {
  const std::string text = manifest_json(manifest);
  io::write_file_atomically(path, std::as_bytes(std::span(text)));
}

}  // namespace smplsynth::dataset
