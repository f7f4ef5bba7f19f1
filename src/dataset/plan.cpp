#include "smplsynth/dataset/plan.hpp"

#include <charconv>
#include <nlohmann/json.hpp>

#include "json_integer.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/dataset/protocol.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/ranges/shipped.hpp"
#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::dataset {

RequestError::RequestError(std::string field, std::string message)
    : Error(join_context(field, message)), field_(std::move(field)), message_(std::move(message)) {}

namespace {

using Json = nlohmann::ordered_json;

// Member k' of `set` drawn uniformly among those other than member k (any member when the set
// has one element).
std::int64_t draw_other(RandomStream& stream, const IdSet& set, std::int64_t k) {
  const std::int64_t n = set.size();
  if (n < 2) return set.at(static_cast<std::int64_t>(stream.below(static_cast<std::uint64_t>(n))));
  return set.at(
      (k + 1 + static_cast<std::int64_t>(stream.below(static_cast<std::uint64_t>(n - 1)))) % n);
}

// ranges[k] of a request, for its errors.
std::string ranges_field(std::size_t k) { return "ranges[" + std::to_string(k) + "]"; }

std::int64_t parse_count(std::string_view text, std::string_view argument, std::size_t k) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value <= 0)
    throw RequestError(ranges_field(k), "'" + std::string(argument) +
                                            "': COUNT must be a positive integer, got '" +
                                            std::string(text) + "'");
  return value;
}

PoseSource load_source(std::string_view argument, std::size_t k, std::int64_t first_pose) {
  std::string_view name = argument;
  std::int64_t count = -1;
  if (const auto colon = argument.rfind(':'); colon != std::string_view::npos) {
    name = argument.substr(0, colon);
    count = parse_count(argument.substr(colon + 1), argument, k);
  }
  const std::filesystem::path path = ranges::resolve_table_path(name);
  const std::vector<std::byte> bytes = io::read_file_bytes(path);
  PoseSource source;
  source.name = std::string(name);
  source.text.assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  source.table = ranges::parse_table(source.text, path.string());
  source.first_pose = first_pose;
  source.count = count;
  return source;
}

void require_positive(std::int64_t value, std::string_view field) {
  if (value <= 0)
    throw RequestError(std::string(field), "must be a positive integer, got " + std::to_string(value));
}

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

// Ids and counts a plan may hold. Every identity's betas and every pose are drawn up front
// (2^24 poses take 4.8 GB); triplet and sample numbers are stored as int32.
constexpr std::int64_t kMaxIds = std::int64_t{1} << 24;
constexpr std::int64_t kMaxTriplets = std::int64_t{1} << 31;
// Shards a plan may cut its splits into (each is a file and a manifest entry).
constexpr std::int64_t kMaxShards = std::int64_t{1} << 20;

// An id set of at least two ids in [0, limit), its intervals ascending and apart, so that every
// triplet can draw two different ids (i ≠ j, p1 ≠ p2).
void check_id_set(const IdSet& set, std::int64_t limit, const std::string& where) {
  std::int64_t end = 0;
  for (const IdSet::Range& range : set.ranges) {
    if (range.first < end || range.last <= range.first || range.last > limit)
      fail(where, "expected ascending, disjoint intervals [first, last) inside [0, " +
                      std::to_string(limit) + "), got [" + std::to_string(range.first) + ", " +
                      std::to_string(range.last) + ")");
    end = range.last;
  }
  if (set.size() < 2)
    fail(where, "needs at least 2 ids (a triplet pairs two different ones), got " +
                    std::to_string(set.size()));
}

// A published list's triplets: as many as the split says, every id inside the split's sets.
template <class Problem>
void check_listed(const SplitPlan& split, const Problem& problem) {
  if (static_cast<std::int64_t>(split.listed.size()) != split.triplets)
    problem(split.list + ": " + std::to_string(split.listed.size()) +
            " listed triplets, the split has " + std::to_string(split.triplets));
  for (std::size_t n = 0; n < split.listed.size(); ++n) {
    const TripletDraw& t = split.listed[n];
    if (!split.identities.contains(t.identity) || !split.identities.contains(t.pose_identity) ||
        !split.poses.contains(t.identity_pose) || !split.poses.contains(t.pose))
      problem(split.list + ": triplet " + std::to_string(n) + " (id" + std::to_string(t.identity) +
              "_" + std::to_string(t.identity_pose) + ", id" + std::to_string(t.pose_identity) +
              "_" + std::to_string(t.pose) + ") lies outside identities " +
              split.identities.to_string() + " × poses " + split.poses.to_string());
  }
}

// What every plan must satisfy before anything is drawn or written from it; `where` names its
// origin (a manifest, or the command line). Error naming the first field that does not.
void check_plan(const Plan& plan, std::string_view where) {
  // A request's plan (where = "") names the request's field; a recorded one its origin and key.
  const auto problem = [&](const std::string& field, const std::string& message) {
    if (where.empty()) throw RequestError(field, message);
    fail(std::string(where) + ": plan: " + field, message);
  };
  if (plan.identities < 2 || plan.identities > kMaxIds)
    problem("identities", "expected 2 to 2^24 (a triplet pairs two identities), got " +
                                std::to_string(plan.identities));
  if (plan.poses < 2 || plan.poses > kMaxIds)
    problem("poses",
         "expected 2 to 2^24 (a triplet pairs two poses), got " + std::to_string(plan.poses));
  std::int64_t next_pose = 0;
  for (const PoseSource& source : plan.pose_sources) {
    if (source.first_pose != next_pose || source.count < 1 || source.count > plan.poses)
      problem("ranges", "the tables must supply consecutive poses from 0 (" + source.name +
                              " starts at " + std::to_string(source.first_pose) + ", expected " +
                              std::to_string(next_pose) + ")");
    next_pose += source.count;
  }
  if (next_pose != plan.poses)
    problem("ranges", "the tables supply " + std::to_string(next_pose) + " poses, the plan has " +
                            std::to_string(plan.poses));
  if (plan.shard_size < 1 || plan.shard_size > kMaxTriplets)
    problem("shard_size", "expected 1 to 2^31, got " + std::to_string(plan.shard_size));
  if (!(plan.pose_noise >= 0.0 && plan.pose_noise < 1.0))
    problem("pose_noise", "expected a standard deviation 0 ≤ σ < 1 metres");
  if (plan.splits.empty()) problem("splits", "expected at least one split");
  std::int64_t shards = 0;
  for (std::size_t k = 0; k < plan.splits.size(); ++k) {
    const SplitPlan& split = plan.splits[k];
    const std::string here = "splits[" + std::to_string(k) + "]";
    if (!is_safe_split_name(split.name))
      problem(here + ".name",
           "expected 1 to 64 letters, digits, '-' or '_', got \"" + split.name + "\"");
    for (std::size_t other = 0; other < k; ++other)
      if (plan.splits[other].name == split.name) problem(here + ".name", "repeats " + split.name);
    check_id_set(split.identities, plan.identities, std::string(where) + ": plan: " + here + ".identities");
    check_id_set(split.poses, plan.poses, std::string(where) + ": plan: " + here + ".poses");
    if (split.triplets < 1 || split.triplets > kMaxTriplets)
      problem(here + ".triplets", "expected 1 to 2^31, got " + std::to_string(split.triplets));
    if (!split.list.empty()) check_listed(split, [&](const std::string& m) { problem(here, m); });
    shards += (split.triplets + plan.shard_size - 1) / plan.shard_size;
  }
  if (shards > kMaxShards)
    problem("shard_size", std::to_string(plan.shard_size) + " cuts the splits into " +
                                std::to_string(shards) + " shards; at most 2^20 are allowed");
}


}  // namespace

// --- IdSet ----------------------------------------------------------------------------------

IdSet IdSet::interval(std::int64_t first, std::int64_t last) {
  return IdSet{{{first, last}}};
}

std::int64_t IdSet::size() const {
  std::int64_t n = 0;
  for (const Range& range : ranges)
    n += range.last - range.first;
  return n;
}

std::int64_t IdSet::at(std::int64_t k) const {
  for (const Range& range : ranges) {
    if (k < range.last - range.first) return range.first + k;
    k -= range.last - range.first;
  }
  SMPLSYNTH_CHECK(false);
}

bool IdSet::contains(std::int64_t id) const {
  for (const Range& range : ranges)
    if (id >= range.first && id < range.last) return true;
  return false;
}

std::string IdSet::to_string() const {
  std::string text;
  for (const Range& range : ranges) {
    if (!text.empty()) text += ',';
    text += std::to_string(range.first);
    if (range.last - range.first > 1) text += '-' + std::to_string(range.last - 1);
  }
  return text;
}

// --- Plan -----------------------------------------------------------------------------------

const SplitPlan& Plan::split(std::string_view name) const {
  std::vector<std::string> names;
  for (const SplitPlan& split : splits) {
    if (split.name == name) return split;
    names.push_back(split.name);
  }
  std::string message = "unknown split (the dataset has ";
  for (std::size_t i = 0; i < names.size(); ++i)
    message.append(i ? ", " : "").append(names[i]);
  message += ")";
  if (const auto close = closest_match(name, names))
    message.append("; did you mean '").append(*close).append("'?");
  fail(name, message);
}

const PoseSource& Plan::source_of_pose(std::int64_t pose) const {
  for (const PoseSource& source : pose_sources)
    if (pose >= source.first_pose && pose < source.first_pose + source.count) return source;
  SMPLSYNTH_CHECK(false);
}

TripletDraw draw_triplet(const Plan& plan, const SplitPlan& split, std::int64_t n) {
  if (!split.listed.empty()) return split.listed[static_cast<std::size_t>(n)];
  RandomStream stream(plan.seed, "dataset.triplet." + split.name, static_cast<std::uint64_t>(n));
  // 1. The identity and the identity mesh's pose.
  const std::int64_t identity_k =
      static_cast<std::int64_t>(stream.below(static_cast<std::uint64_t>(split.identities.size())));
  const std::int64_t identity_pose_k =
      static_cast<std::int64_t>(stream.below(static_cast<std::uint64_t>(split.poses.size())));
  // 2. The pose mesh: another identity in another pose.
  TripletDraw triplet;
  triplet.identity = split.identities.at(identity_k);
  triplet.identity_pose = split.poses.at(identity_pose_k);
  triplet.pose_identity = draw_other(stream, split.identities, identity_k);
  triplet.pose = draw_other(stream, split.poses, identity_pose_k);
  return triplet;
}

namespace {

// The request's settings that need no drawing, checked.
Plan plan_settings(const PlanRequest& request) {
  Plan plan;
  plan.seed = request.seed;
  plan.preset = request.preset.empty() && !request.protocol.empty() ? "npt" : request.preset;
  plan.streams = plan.preset == "npt-released" ? Streams::kNptReleased : Streams::kCounter;
  plan.layout = request.layout;
  plan.obj_names = request.obj_names;
  if (request.obj_names != ObjNames::kId && request.layout != Layout::kNptObj)
    throw RequestError("obj_names", "names the files of --layout npt-obj only");
  plan.shuffle_vertices = request.shuffle_vertices;
  plan.compression = request.compression;
  plan.pose_noise = request.pose_noise;
  require_positive(request.shard_size, "shard_size");
  plan.shard_size = request.shard_size;
  if (!(request.pose_noise >= 0.0 && request.pose_noise < 1.0))
    throw RequestError("pose_noise", "must be a standard deviation in metres, 0 ≤ σ < 1, got " +
                                         std::to_string(request.pose_noise));
  // The OBJ tree holds each (identity, pose) mesh once, clean and in model order: NPT-family
  // loaders shuffle it themselves, and noise belongs to a triplet's pose mesh, not to a file.
  if (request.layout == Layout::kNptObj && (request.shuffle_vertices || request.pose_noise > 0))
    throw RequestError("layout",
                       "npt-obj: shuffled vertices and pose noise apply to the h5 layout only");
  return plan;
}

// The "TABLE[:COUNT]" arguments the plan's poses come from: the preset's, the request's, or
// npt-code alone.
std::vector<std::string> table_arguments(const Plan& plan, const PlanRequest& request) {
  if (plan.preset == "npt" || plan.preset == "npt-released") {
    // The protocol fixes the bodies; only the train triplet count may change.
    if (!request.ranges.empty() || request.identities >= 0 || request.poses >= 0)
      throw RequestError("preset", plan.preset +
                                       " fixes the ranges, identities and poses (30 "
                                       "identities, 800 poses from npt-code:400 and "
                                       "npt-code-straight:400); leave them out");
    return {"npt-code:400", "npt-code-straight:400"};
  }
  if (!request.preset.empty()) {
    const std::vector<std::string> presets{"npt", "npt-released"};
    std::string message = request.preset + ": unknown preset (known: npt, npt-released)";
    if (const auto close = closest_match(request.preset, presets))
      message.append("; did you mean '").append(*close).append("'?");
    throw RequestError("preset", message);
  }
  return request.ranges.empty() ? std::vector<std::string>{"npt-code"} : request.ranges;
}

// plan.pose_sources and plan.poses from the table arguments, in order; a table without COUNT
// takes the poses the others leave of `poses` (-1: 400 then, else the COUNTs' sum).
void add_pose_sources(Plan& plan, const std::vector<std::string>& ranges, std::int64_t poses) {
  std::int64_t first_pose = 0;
  int open_ended = -1;
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    const std::string& argument = ranges[k];
    plan.pose_sources.push_back(load_source(argument, k, first_pose));
    PoseSource& source = plan.pose_sources.back();
    if (source.count < 0) {
      if (open_ended >= 0)
        throw RequestError(ranges_field(k),
                           "'" + argument + "': only one table may leave out its COUNT");
      open_ended = static_cast<int>(plan.pose_sources.size()) - 1;
      source.count = 0;
    }
    first_pose += source.count;
  }
  const std::int64_t counted = first_pose;
  plan.poses = poses >= 0 ? poses : (open_ended >= 0 ? 400 : counted);
  require_positive(plan.poses, "poses");
  if (open_ended < 0) {
    if (plan.poses != counted)
      throw RequestError("poses", std::to_string(plan.poses) +
                                      " does not match the tables' COUNTs, which add up to " +
                                      std::to_string(counted));
    return;
  }
  if (plan.poses <= counted)
    throw RequestError("poses", std::to_string(plan.poses) + " leaves no poses for the table " +
                                    ranges[static_cast<std::size_t>(open_ended)] +
                                    " (the others take " + std::to_string(counted) + ")");
  plan.pose_sources[static_cast<std::size_t>(open_ended)].count = plan.poses - counted;
  std::int64_t next = 0;
  for (PoseSource& source : plan.pose_sources) {
    source.first_pose = next;
    next += source.count;
  }
}

// plan.identities and plan.splits: the preset's protocol, or one train split of everything.
void add_splits(Plan& plan, const PlanRequest& request) {
  const bool npt = !plan.preset.empty();
  plan.identities = request.identities >= 0 ? request.identities : (npt ? 30 : 16);
  require_positive(plan.identities, "identities");
  const std::int64_t train =
      request.triplets >= 0 ? request.triplets : (npt ? kNptTrainTriplets : 1000);
  require_positive(train, "triplets");
  if (npt) {
    plan.protocol = request.protocol.empty() ? "npt" : request.protocol;
    plan.splits = protocol_splits(find_protocol(plan.protocol), train);
  } else {
    plan.splits = {{"train",
                    IdSet::interval(0, plan.identities),
                    IdSet::interval(0, plan.poses),
                    train,
                    {},
                    {}}};
  }
}

}  // namespace

Plan make_plan(const PlanRequest& request) {
  Plan plan = plan_settings(request);
  add_pose_sources(plan, table_arguments(plan, request), request.poses);
  add_splits(plan, request);
  check_plan(plan, "");
  return plan;
}

namespace {

// Keys that a plan of the first format (before protocols and the authors' streams) lacks are
// written only when they differ from what such a plan meant, so its JSON, and the identity of
// every dataset made with it, stay as they were.
bool records_protocol(const Plan& plan) {
  return !plan.protocol.empty() && !(plan.preset == "npt" && plan.protocol == "npt");
}

// The sampler that drew the poses of `source`: the authors' function for their streams.
std::string pose_sampler(const Plan& plan, const PoseSource& source) {
  if (plan.streams == Streams::kCounter) return "smplsynth";
  return source.name == "npt-code-straight" ? "random_pose_straight" : "random_pose";
}

Json listed_json(const SplitPlan& split) {
  Json triplets = Json::array();
  for (const TripletDraw& t : split.listed)
    triplets.push_back({t.identity, t.identity_pose, t.pose_identity, t.pose});
  return triplets;
}

}  // namespace

std::string plan_json(const Plan& plan) {
  Json json;
  json["seed"] = plan.seed;
  json["preset"] = plan.preset;
  if (records_protocol(plan)) json["protocol"] = plan.protocol;
  if (plan.streams != Streams::kCounter) json["streams"] = name_of(kStreamsNames, plan.streams);
  json["model"] = {{"name", plan.model_name}, {"sha256", plan.model_sha256}};
  json["identities"] = plan.identities;
  json["poses"] = plan.poses;
  json["ranges"] = Json::array();
  for (const PoseSource& source : plan.pose_sources) {
    json["ranges"].push_back({{"name", source.name},
                              {"first_pose", source.first_pose},
                              {"count", source.count},
                              {"sha256", sha256_hex(std::as_bytes(std::span(source.text)))},
                              {"toml", source.text}});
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
      json["splits"].back()["listed"] = listed_json(split);
    }
  }
  json["layout"] = to_string(plan.layout);
  if (plan.obj_names != ObjNames::kId) json["obj_names"] = name_of(kObjNamesNames, plan.obj_names);
  json["shard_size"] = plan.shard_size;
  json["shuffle_vertices"] = plan.shuffle_vertices;
  json["pose_noise"] = plan.pose_noise;
  json["compression"] = to_string(plan.compression);
  return json.dump(2);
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
    plan.preset = field("preset").get<std::string>();
    plan.protocol = json.contains("protocol") ? field("protocol").get<std::string>()
                                              : (plan.preset.empty() ? "" : "npt");
    if (json.contains("streams"))
      plan.streams = parse_named(kStreamsNames, field("streams").get<std::string>(),
                                 join_context(where, "plan: streams"));
    plan.model_name = field("model").at("name").get<std::string>();
    plan.model_sha256 = field("model").at("sha256").get<std::string>();
    plan.identities = json_integer<std::int64_t>(field("identities"));
    plan.poses = json_integer<std::int64_t>(field("poses"));
    for (const Json& source : field("ranges")) {
      PoseSource pose_source;
      pose_source.name = source.at("name").get<std::string>();
      pose_source.text = source.at("toml").get<std::string>();
      pose_source.table = ranges::parse_table(pose_source.text, pose_source.name);
      pose_source.first_pose = json_integer<std::int64_t>(source.at("first_pose"));
      pose_source.count = json_integer<std::int64_t>(source.at("count"));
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
