// A plan as canonical JSON (the manifest's "plan"), and back.
#include <nlohmann/json.hpp>

#include "json_integer.hpp"
#include "plan_check.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::dataset {
namespace {

using Json = nlohmann::ordered_json;

Json id_set_json(const IdSet& set) {
  Json ranges = Json::array();
  for (const IdSet::Range& range : set.ranges)
    ranges.push_back({range.first, range.last});
  return ranges;
}

IdSet id_set_from(const Json& json) {
  IdSet set;
  for (const Json& range : json)
    set.ranges.push_back(
        {json_integer<std::int64_t>(range.at(0)), json_integer<std::int64_t>(range.at(1))});
  return set;
}

// Keys that a plan of the first format (before protocols and the authors' streams) lacks are
// written only when they differ from what such a plan meant, so its JSON, and the identity of
// every dataset made with it, stay as they were.
bool records_protocol(const Plan& plan) {
  return !plan.protocol.empty() && !(plan.preset == Preset::kNpt && plan.protocol == "npt");
}

// The sampler that drew the poses of `source`: the authors' function for their streams.
std::string pose_sampler(const Plan& plan, const PoseSource& source) {
  if (plan.streams == Streams::kCounter) return "smplsynth";
  return source.name == "npt-code-straight" ? "random_pose_straight" : "random_pose";
}

// A motion source's files: what `verify` and `--resume` compare the files on disk with.
Json motion_json(const MotionSource& motion) {
  Json files = Json::array();
  for (const ranges::MotionFile& file : motion.files)
    files.push_back({{"path", file.path.string()},
                     {"sha256", file.sha256},
                     {"layout", file.layout},
                     {"frames", file.frames},
                     {"frames_taken", file.frames_taken}});
  return {{"files", files}};
}

MotionSource motion_from_json(const Json& json) {
  MotionSource motion;
  for (const Json& file : json.at("files")) {
    ranges::MotionFile record;
    record.path = file.at("path").get<std::string>();
    record.sha256 = file.at("sha256").get<std::string>();
    record.layout = file.at("layout").get<std::string>();
    record.frames = json_integer<std::int64_t>(file.at("frames"));
    record.frames_taken = json_integer<std::int64_t>(file.at("frames_taken"));
    motion.files.push_back(std::move(record));
  }
  return motion;
}

Json listed_json(const SplitPlan& split) {
  Json triplets = Json::array();
  for (const TripletDraw& t : split.listed)
    triplets.push_back({t.identity, t.identity_pose, t.pose_identity, t.pose});
  return triplets;
}

}  // namespace

std::string plan_json(const Plan& plan, ListedTriplets listed) {
  Json json;
  json["seed"] = plan.seed;
  json["preset"] = name_of(kPresetNames, plan.preset);
  if (records_protocol(plan)) json["protocol"] = plan.protocol;
  if (plan.streams != Streams::kCounter) json["streams"] = name_of(kStreamsNames, plan.streams);
  json["model"] = {{"name", plan.model_name}, {"sha256", plan.model_sha256}};
  if (!plan.smal_data.empty())  // absent: the model's own toys, or no toys at all
    json["smal_data"] = {{"path", plan.smal_data}, {"sha256", plan.smal_data_sha256}};
  json["identities"] = plan.identities;
  json["poses"] = plan.poses;
  json["ranges"] = Json::array();
  for (const PoseSource& source : plan.pose_sources) {
    if (source.motion) {
      json["ranges"].push_back({{"name", source.name},
                                {"first_pose", source.first_pose},
                                {"count", source.count},
                                {"motion", motion_json(*source.motion)}});
      continue;
    }
    json["ranges"].push_back({{"name", source.name},
                              {"first_pose", source.first_pose},
                              {"count", source.count},
                              {"sha256", sha256_hex(std::as_bytes(std::span(source.text)))},
                              {"toml", source.text}});
    for (const JoinedTable& joined : source.joined)
      json["ranges"].back()["joined"].push_back(
          {{"name", joined.name},
           {"sha256", sha256_hex(std::as_bytes(std::span(joined.text)))},
           {"toml", joined.text}});
    if (plan.streams != Streams::kCounter)
      json["ranges"].back()["sampler"] = pose_sampler(plan, source);
  }
  json["betas_from"] = plan.pose_sources.empty() ? "" : plan.pose_sources.front().name;
  json["splits"] = Json::array();
  for (const SplitPlan& split : plan.splits) {
    json["splits"].push_back({{"name", split.name},
                              {"identities", id_set_json(split.identities)},
                              {"poses", id_set_json(split.poses)},
                              {"triplets", split.triplets}});
    if (!split.list.empty()) {
      json["splits"].back()["list"] = split.list;
      const Json triplets = listed_json(split);
      if (listed == ListedTriplets::kInFull) {
        json["splits"].back()["listed"] = triplets;
      } else {
        const std::string compact = triplets.dump();
        json["splits"].back()["listed_sha256"] = sha256_hex(std::as_bytes(std::span(compact)));
      }
    }
  }
  json["layout"] = to_string(plan.layout);
  if (plan.obj_names != ObjNames::kId) json["obj_names"] = name_of(kObjNamesNames, plan.obj_names);
  json["shard_size"] = plan.shard_size;
  json["shuffle_vertices"] = plan.shuffle_vertices;
  json["pose_noise"] = plan.pose_noise;
  if (plan.reject_intersecting) json["reject_intersecting"] = true;  // absent: as before
  json["compression"] = to_string(plan.compression);
  return json.dump(2);
}

bool is_shard_plan(std::string_view json, const Plan& plan) {
  return json == plan_json(plan, ListedTriplets::kByDigest) || json == plan_json(plan);
}

Plan plan_from_json(std::string_view text, std::string_view where) {
  const Json json = Json::parse(text, nullptr, false);
  if (json.is_discarded() || !json.is_object()) fail(where, "plan: expected a JSON object");
  std::string key;
  try {
    Plan plan;
    const auto field = [&](const char* name) -> const Json& {
      key = name;
      return json.at(name);
    };
    plan.seed = json_integer<std::uint64_t>(field("seed"));
    plan.preset = parse_named(kPresetNames, field("preset").get<std::string>(),
                              join_context(where, "plan: preset"));
    plan.protocol = json.contains("protocol") ? field("protocol").get<std::string>()
                                              : (plan.preset == Preset::kNone ? "" : "npt");
    if (json.contains("streams"))
      plan.streams = parse_named(kStreamsNames, field("streams").get<std::string>(),
                                 join_context(where, "plan: streams"));
    plan.model_name = field("model").at("name").get<std::string>();
    plan.model_sha256 = field("model").at("sha256").get<std::string>();
    if (json.contains("smal_data")) {
      plan.smal_data = field("smal_data").at("path").get<std::string>();
      plan.smal_data_sha256 = field("smal_data").at("sha256").get<std::string>();
    }
    plan.identities = json_integer<std::int64_t>(field("identities"));
    plan.poses = json_integer<std::int64_t>(field("poses"));
    for (const Json& source : field("ranges")) {
      PoseSource pose_source;
      pose_source.name = source.at("name").get<std::string>();
      pose_source.first_pose = json_integer<std::int64_t>(source.at("first_pose"));
      pose_source.count = json_integer<std::int64_t>(source.at("count"));
      if (source.contains("motion")) {
        pose_source.motion = motion_from_json(source.at("motion"));
        plan.pose_sources.push_back(std::move(pose_source));
        continue;
      }
      pose_source.text = source.at("toml").get<std::string>();
      std::vector<ranges::RangeTable> tables{
          ranges::parse_table(pose_source.text, pose_source.name)};
      if (source.contains("joined"))
        for (const Json& joined : source.at("joined")) {
          pose_source.joined.push_back(
              {joined.at("name").get<std::string>(), joined.at("toml").get<std::string>()});
          tables.push_back(
              ranges::parse_table(pose_source.joined.back().text, pose_source.joined.back().name));
        }
      pose_source.table = ranges::join_tables(tables);
      plan.pose_sources.push_back(std::move(pose_source));
    }
    for (const Json& split : field("splits")) {
      plan.splits.push_back({split.at("name").get<std::string>(),
                             id_set_from(split.at("identities")),
                             id_set_from(split.at("poses")),
                             json_integer<std::int64_t>(split.at("triplets")),
                             {},
                             {}});
      if (split.contains("list")) {
        plan.splits.back().list = split.at("list").get<std::string>();
        for (const Json& t : split.at("listed"))
          plan.splits.back().listed.push_back(
              {json_integer<std::int64_t>(t.at(0)), json_integer<std::int64_t>(t.at(1)),
               json_integer<std::int64_t>(t.at(2)), json_integer<std::int64_t>(t.at(3))});
      }
    }
    plan.layout = parse_layout(field("layout").get<std::string>(), join_context(where, "plan: layout"));
    if (json.contains("obj_names"))
      plan.obj_names = parse_named(kObjNamesNames, field("obj_names").get<std::string>(),
                                   join_context(where, "plan: obj_names"));
    plan.shard_size = json_integer<std::int64_t>(field("shard_size"));
    plan.shuffle_vertices = field("shuffle_vertices").get<bool>();
    plan.pose_noise = field("pose_noise").get<double>();
    if (json.contains("reject_intersecting"))
      plan.reject_intersecting = field("reject_intersecting").get<bool>();
    plan.compression = parse_compression(field("compression").get<std::string>(),
                                         join_context(where, "plan: compression"));
    if (plan_json(plan) != json.dump(2)) fail(where, "plan: not in canonical form");
    check_plan(plan, where);
    return plan;
  } catch (const nlohmann::json::exception& error) {
    fail(where, "plan: " + key + ": " + error.what());
  }
}

}  // namespace smplsynth::dataset
