// The plan's lookups, the triplet draw, and the one validator every plan passes (a request's, in
// plan_request.cpp, and a recorded one, in plan_json.cpp).
#include "smplsynth/dataset/plan.hpp"

#include "plan_check.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/dataset/schema.hpp"

namespace smplsynth::dataset {
namespace {

// Member k' of `set` drawn uniformly among those other than member k (any member when the set
// has one element).
std::int64_t draw_other(RandomStream& stream, const IdSet& set, std::int64_t k) {
  const std::int64_t n = set.size();
  if (n < 2) return set.at(static_cast<std::int64_t>(stream.below(static_cast<std::uint64_t>(n))));
  return set.at(
      (k + 1 + static_cast<std::int64_t>(stream.below(static_cast<std::uint64_t>(n - 1)))) % n);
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

}  // namespace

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
  if (plan.shard_size < 1)
    problem("shard_size", "must be a positive integer, got " + std::to_string(plan.shard_size));
  if (plan.shard_size > kMaxTriplets)
    problem("shard_size", "expected at most 2^31, got " + std::to_string(plan.shard_size));
  if (!(plan.pose_noise >= 0.0 && plan.pose_noise < 1.0))
    problem("pose_noise", "must be a standard deviation in metres, 0 ≤ σ < 1, got " +
                              std::to_string(plan.pose_noise));
  if (!plan.smal_data.empty() && plan.preset != Preset::kSmal)
    problem("smal_data", "gives the toys of `preset` smal, not those of preset " +
                             std::string(name_of(kPresetNames, plan.preset)));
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

const SplitPlan& Plan::split(std::string_view name) const {
  std::vector<std::string> names;
  for (const SplitPlan& split : splits) {
    if (split.name == name) return split;
    names.push_back(split.name);
  }
  fail("", unknown_name("split", name, names));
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

}  // namespace smplsynth::dataset
