// PlanRequest → Plan: the steps of make_plan, each naming the request's field in its errors.
#include <charconv>

#include "plan_check.hpp"
#include "smplsynth/body/model.hpp"
#include "smplsynth/body/smal_data.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/protocol.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/ranges/motion_file.hpp"
#include "smplsynth/ranges/shipped.hpp"
#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::dataset {

RequestError::RequestError(std::string field, std::string message)
    : Error(join_context(field, message)), field_(std::move(field)), message_(std::move(message)) {}

namespace {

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

// TABLE[+TABLE...][:COUNT]: one table, or several joined (ranges::join_tables).
PoseSource load_source(std::string_view argument, std::size_t k, std::int64_t first_pose) {
  std::string_view name = argument;
  std::int64_t count = -1;
  if (const auto colon = argument.rfind(':'); colon != std::string_view::npos) {
    name = argument.substr(0, colon);
    count = parse_count(argument.substr(colon + 1), argument, k);
  }
  PoseSource source;
  source.name = std::string(name);
  std::vector<ranges::RangeTable> tables;
  for (std::size_t begin = 0; begin <= name.size();) {
    const std::size_t plus = std::min(name.find('+', begin), name.size());
    const std::string part(name.substr(begin, plus - begin));
    if (part.empty())
      throw RequestError(ranges_field(k), "'" + std::string(argument) +
                                              "': expected TABLE[+TABLE...][:COUNT], got an "
                                              "empty table name");
    const std::filesystem::path path = ranges::resolve_table_path(part);
    const std::vector<std::byte> bytes = io::read_file_bytes(path);
    std::string text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    tables.push_back(ranges::parse_table(text, path.string()));
    if (begin == 0)
      source.text = std::move(text);
    else
      source.joined.push_back({part, std::move(text)});
    begin = plus + 1;
  }
  source.table = ranges::join_tables(tables);
  source.first_pose = first_pose;
  source.count = count;
  return source;
}

void require_positive(std::int64_t value, std::string_view field) {
  if (value <= 0)
    throw RequestError(std::string(field), "must be a positive integer, got " + std::to_string(value));
}

// The request's settings that need no drawing, checked.
Plan plan_settings(const PlanRequest& request) {
  Plan plan;
  plan.seed = request.seed;
  // A protocol without a preset implies the preset whose bodies it splits.
  plan.preset = request.preset == Preset::kNone && !request.protocol.empty()
                    ? find_protocol(request.protocol).bodies
                    : request.preset;
  plan.streams = plan.preset == Preset::kNptReleased ? Streams::kNptReleased : Streams::kCounter;
  plan.layout = request.layout;
  plan.obj_names = request.obj_names;
  if (request.obj_names != ObjNames::kId && request.layout != Layout::kNptObj)
    throw RequestError("obj_names", "names the files of `layout` npt-obj only");
  plan.shuffle_vertices = request.shuffle_vertices;
  plan.compression = request.compression;
  plan.pose_noise = request.pose_noise;
  plan.reject_intersecting = request.reject_intersecting;
  plan.shard_size = request.shard_size;
  // A mesh tree holds each (identity, pose) mesh once, clean and in model order: NPT-family
  // loaders shuffle it themselves, and noise belongs to a triplet's pose mesh, not to a file.
  if (is_mesh_tree(request.layout) && (request.shuffle_vertices || request.pose_noise > 0))
    throw RequestError("layout", std::string(to_string(request.layout)) +
                                     ": shuffled vertices and pose noise apply to the h5 layout "
                                     "only");
  return plan;
}

// The "TABLE[:COUNT]" arguments the plan's poses come from: the preset's, the request's, or
// npt-code alone.
std::vector<std::string> table_arguments(const Plan& plan, const PlanRequest& request) {
  if (plan.preset != Preset::kNone) {
    // The protocol fixes the bodies; only the train triplet count may change.
    const bool animals = plan.preset == Preset::kSmal;
    if (!request.ranges.empty() || !request.poses_from.empty() || request.identities >= 0 ||
        request.poses >= 0)
      throw RequestError("preset", std::string(name_of(kPresetNames, plan.preset)) +
                                       " fixes the ranges, identities and poses (" +
                                       (animals ? "the model's 41 toys, 600 poses from smal"
                                                : "30 identities, 800 poses from npt-code:400 "
                                                  "and npt-code-straight:400") +
                                       "); leave them out");
    if (animals) return {"smal:" + std::to_string(kSmalPoses)};
    return {"npt-code:400", "npt-code-straight:400"};
  }
  if (request.ranges.empty() && !request.poses_from.empty()) return {};  // motion only
  return request.ranges.empty() ? std::vector<std::string>{"npt-code"} : request.ranges;
}

// The poses of motion spec `poses_from[k]`: every frame it selects, counted now (the frames are
// read again, and their files' SHA-256 checked, when the dataset is made).
PoseSource motion_source(const std::string& spec, std::size_t k, std::int64_t first_pose) {
  const std::string field = "poses_from[" + std::to_string(k) + "]";
  ranges::MotionPoses read;
  try {
    read = ranges::read_motion_poses(ranges::parse_motion_spec(spec), body::smpl_joint_names());
  } catch (const Error& e) {
    throw RequestError(field, e.what());
  }
  PoseSource source;
  source.name = spec;
  source.motion = MotionSource{std::move(read.files)};
  source.first_pose = first_pose;
  source.count = read.poses.rows();
  return source;
}

// plan.pose_sources and plan.poses from the table arguments, in order; a table without COUNT
// takes the poses the others leave of `poses` (-1: kDefaultPoses then, else the COUNTs' sum).
void add_pose_sources(Plan& plan, const std::vector<std::string>& ranges,
                      const std::vector<std::string>& poses_from, std::int64_t poses) {
  std::int64_t first_pose = 0;
  int open_ended = -1;
  const auto add_motion = [&] {
    for (std::size_t k = 0; k < poses_from.size(); ++k) {
      plan.pose_sources.push_back(motion_source(poses_from[k], k, first_pose));
      first_pose += plan.pose_sources.back().count;
    }
  };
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
  add_motion();
  const std::int64_t counted = first_pose;
  plan.poses = poses >= 0 ? poses : (open_ended >= 0 ? kDefaultPoses : counted);
  require_positive(plan.poses, "poses");
  if (open_ended < 0) {
    if (plan.poses != counted)
      throw RequestError("poses", std::to_string(plan.poses) +
                                      " does not match the tables' COUNTs and the motion files' "
                                      "frames, which add up to " +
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
  const bool npt = plan.preset != Preset::kNone;
  const bool animals = plan.preset == Preset::kSmal;
  plan.identities = request.identities >= 0 ? request.identities
                    : animals               ? kSmalIdentities
                    : npt                   ? kNptIdentities
                                            : kDefaultIdentities;
  require_positive(plan.identities, "identities");
  const std::int64_t train = request.triplets >= 0 ? request.triplets
                             : animals             ? kSmalTrainTriplets
                             : npt                 ? kNptTrainTriplets
                                                   : kDefaultTrainTriplets;
  require_positive(train, "triplets");
  if (npt) {
    plan.protocol = !request.protocol.empty() ? request.protocol
                    : animals                 ? "3d-corenet-smal"
                                              : "npt";
    const Protocol& protocol = find_protocol(plan.protocol);
    const Preset bodies = plan.preset == Preset::kNptReleased ? Preset::kNpt : plan.preset;
    if (protocol.bodies != bodies)
      throw RequestError("protocol", "'" + plan.protocol + "' splits the " +
                                         (protocol.bodies == Preset::kSmal ? "animals" : "humans") +
                                         " of preset " +
                                         std::string(name_of(kPresetNames, protocol.bodies)) +
                                         ", not those of " +
                                         std::string(name_of(kPresetNames, plan.preset)));
    plan.splits = protocol_splits(protocol, train);
  } else {
    plan.splits = {{"train",
                    IdSet::interval(0, plan.identities),
                    IdSet::interval(0, plan.poses),
                    train,
                    {},
                    {}}};
  }
}

// plan.smal_data and its SHA-256 from request.smal_data, parsed now so that a file that is not
// SMAL's data is refused at once (SampleMaker reads it again, checks the digest, and fits the
// toys to the model).
void add_smal_data(Plan& plan, const PlanRequest& request) {
  plan.smal_data = request.smal_data;
  if (request.smal_data.empty() || plan.preset != Preset::kSmal) return;  // check_plan refuses
  std::vector<std::byte> bytes;
  try {
    bytes = io::read_file_bytes(request.smal_data);
    (void)body::parse_smal_data(bytes, request.smal_data);  // its sizes: SampleMaker's check
  } catch (const Error& e) {
    throw RequestError("smal_data", e.what());
  }
  plan.smal_data_sha256 = sha256_hex(bytes);
}

}  // namespace

Plan make_plan(const PlanRequest& request) {
  Plan plan = plan_settings(request);
  add_smal_data(plan, request);
  add_pose_sources(plan, table_arguments(plan, request), request.poses_from, request.poses);
  add_splits(plan, request);
  check_plan(plan, "");
  return plan;
}

}  // namespace smplsynth::dataset
