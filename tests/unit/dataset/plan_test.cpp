#include "smplsynth/dataset/plan.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "support/test_data.hpp"

namespace smplsynth::dataset {
namespace {

using testing::throws_error_with;

Plan npt_plan(std::int64_t train = -1) {
  PlanRequest request;
  request.preset = Preset::kNpt;
  request.triplets = train;
  return make_plan(request);
}

TEST(DatasetPlan, NptPresetIsTheProtocolOfTheReleasedCode) {
  const Plan plan = npt_plan();
  EXPECT_EQ(plan.identities, 30);
  EXPECT_EQ(plan.poses, 800);
  ASSERT_EQ(plan.pose_sources.size(), 2u);
  EXPECT_EQ(plan.pose_sources[0].name, "npt-code");
  EXPECT_EQ(plan.pose_sources[0].first_pose, 0);
  EXPECT_EQ(plan.pose_sources[0].count, 400);
  EXPECT_EQ(plan.pose_sources[1].name, "npt-code-straight");
  EXPECT_EQ(plan.pose_sources[1].first_pose, 400);
  EXPECT_EQ(&plan.source_of_pose(399), &plan.pose_sources[0]);
  EXPECT_EQ(&plan.source_of_pose(400), &plan.pose_sources[1]);
  ASSERT_EQ(plan.splits.size(), 3u);
  EXPECT_EQ(plan.split("train").triplets, 4000);
  EXPECT_EQ(plan.split("train").identities.to_string(), "0-15");
  EXPECT_EQ(plan.split("train").poses.to_string(), "200-599");
  EXPECT_EQ(plan.split("test-seen").triplets, 72);
  EXPECT_EQ(plan.split("test-seen").identities.to_string(), "16-29");
  EXPECT_EQ(plan.split("test-seen").poses.to_string(), "200-599");
  EXPECT_EQ(plan.split("test-unseen").triplets, 72);
  EXPECT_EQ(plan.split("test-unseen").poses.to_string(), "0-199,600-799");
  EXPECT_EQ(npt_plan(123).split("train").triplets, 123);
}

TEST(DatasetPlan, TripletsStayInsideTheirSplitAndNeverPairABodyWithItself) {
  const Plan plan = npt_plan();
  for (const SplitPlan& split : plan.splits) {
    std::set<std::int64_t> identities_seen;
    for (std::int64_t n = 0; n < split.triplets; ++n) {
      const TripletDraw t = draw_triplet(plan, split, n);
      EXPECT_TRUE(split.identities.contains(t.identity)) << split.name << " " << n;
      EXPECT_TRUE(split.identities.contains(t.pose_identity)) << split.name << " " << n;
      EXPECT_TRUE(split.poses.contains(t.identity_pose)) << split.name << " " << n;
      EXPECT_TRUE(split.poses.contains(t.pose)) << split.name << " " << n;
      EXPECT_NE(t.identity, t.pose_identity);
      EXPECT_NE(t.identity_pose, t.pose);
      identities_seen.insert(t.identity);
    }
    // 4000 (or 72) uniform draws over 16 (or 14) identities miss none of them.
    EXPECT_EQ(static_cast<std::int64_t>(identities_seen.size()), split.identities.size())
        << split.name;
  }
  // A pure function of (seed, split, n).
  const TripletDraw a = draw_triplet(plan, plan.split("train"), 17);
  const TripletDraw b = draw_triplet(npt_plan(), npt_plan().split("train"), 17);
  EXPECT_EQ(a.identity, b.identity);
  EXPECT_EQ(a.pose, b.pose);
}

TEST(DatasetPlan, DefaultPlanAndCountsFromSeveralTables) {
  PlanRequest request;
  request.ranges = {"npt-code:5", "npt-code-straight"};
  request.poses = 12;
  request.identities = 3;
  request.triplets = 9;
  const Plan plan = make_plan(request);
  EXPECT_EQ(plan.poses, 12);
  EXPECT_EQ(plan.pose_sources[1].first_pose, 5);
  EXPECT_EQ(plan.pose_sources[1].count, 7);
  ASSERT_EQ(plan.splits.size(), 1u);
  EXPECT_EQ(plan.splits[0].name, "train");
  EXPECT_EQ(plan.splits[0].identities.to_string(), "0-2");
  EXPECT_EQ(plan.splits[0].poses.to_string(), "0-11");
}

TEST(DatasetPlan, JsonRoundTripsAndCommandNamesWhatMatters) {
  PlanRequest request;
  request.ranges = {"npt-code:4"};
  request.identities = 2;
  request.triplets = 5;
  request.seed = 7;
  request.shuffle_vertices = true;
  request.pose_noise = 0.01;
  Plan plan = make_plan(request);
  plan.model_sha256 = "abc";
  const std::string json = plan_json(plan);
  EXPECT_EQ(plan_json(plan_from_json(json, "manifest.json")), json);
  EXPECT_TRUE(throws_error_with([] { plan_from_json("{\"seed\": 1}", "m.json"); },
                                {"m.json", "plan", "preset"}));
  EXPECT_TRUE(throws_error_with([] { plan_from_json("[1,2", "m.json"); },
                                {"m.json", "expected a JSON object"}));
}

// An integer field holding a number that is not an integer, or one past int64, is an error naming
// the key: nlohmann's own conversion casts it, which is undefined for 2.1e74 (a fuzzing finding).
TEST(DatasetPlan, IntegerFieldsThatAreNotIntegersAreErrors) {
  PlanRequest request;
  request.ranges = {"npt-code:4"};
  request.identities = 2;
  request.triplets = 5;
  const std::string json = plan_json(make_plan(request));
  const std::string poses = "\"poses\": 4,";
  ASSERT_NE(json.find(poses), std::string::npos) << json;
  for (const char* value : {"2.1e74", "4.5", "-1e300", "18446744073709551615"}) {
    std::string bad = json;
    bad.replace(bad.find(poses), poses.size(), std::string("\"poses\": ") + value + ",");
    EXPECT_TRUE(throws_error_with([&] { plan_from_json(bad, "m.json"); },
                                  {"m.json: plan: poses", "expected an integer"}))
        << value;
  }
}

// The library names the request's fields, not the command line's flags (the CLI maps them).
::testing::AssertionResult refused(const PlanRequest& request, std::string_view field,
                                   std::initializer_list<std::string_view> fragments) {
  try {
    make_plan(request);
  } catch (const RequestError& e) {
    if (e.field() != field)
      return ::testing::AssertionFailure() << "field " << e.field() << ", expected " << field;
    return throws_error_with([&] { throw e; }, fragments);
  }
  return ::testing::AssertionFailure() << "make_plan accepted the request";
}

TEST(DatasetPlan, BadRequestsNameTheField) {
  EXPECT_TRUE(throws_error_with([] { parse_named(kPresetNames, "nptt", "preset"); },
                                {"preset: unknown value 'nptt'; expected npt, npt-released or smal; "
                                 "did you mean 'npt'?"}));
  PlanRequest zero;
  zero.shard_size = 0;
  EXPECT_TRUE(refused(zero, "shard_size", {"shard_size: must be a positive integer, got 0"}));
  PlanRequest bad_count;
  bad_count.ranges = {"npt-code:2", "npt-code:zero"};
  EXPECT_TRUE(refused(bad_count, "ranges[1]",
                      {"ranges[1]: 'npt-code:zero': COUNT must be a positive integer"}));
  PlanRequest mismatch;
  mismatch.ranges = {"npt-code:5"};
  mismatch.poses = 6;
  EXPECT_TRUE(refused(mismatch, "poses", {"poses: 6", "add up to 5"}));
  PlanRequest fixed;
  fixed.preset = Preset::kNpt;
  fixed.identities = 4;
  EXPECT_TRUE(refused(fixed, "preset", {"preset: npt fixes", "leave them out"}));
  PlanRequest noisy_tree;
  noisy_tree.layout = Layout::kNptObj;
  noisy_tree.pose_noise = 0.01;
  EXPECT_TRUE(refused(noisy_tree, "layout", {"apply to the h5 layout only"}));
  PlanRequest missing;
  missing.ranges = {"npt-cod"};
  EXPECT_TRUE(throws_error_with([&] { make_plan(missing); },
                                {"npt-cod: no such file; unknown shipped table 'npt-cod'", "did you mean 'npt-code'"}));
  EXPECT_TRUE(throws_error_with([] { npt_plan().split("tset"); },
                                {"unknown split 'tset'; expected train, test-seen or test-unseen"}));
  PlanRequest lonely;
  lonely.identities = 1;
  EXPECT_TRUE(
      refused(lonely, "identities", {"identities: expected 2 to 2^24", "two identities", "got 1"}));
}

// A manifest's plan is checked before anything is drawn from it or written where it says: each
// edit below keeps the JSON canonical, so only the plan's meaning is wrong.
TEST(DatasetPlan, ManifestPlansThatCannotBeMadeAreRefused) {
  const nlohmann::ordered_json good = nlohmann::ordered_json::parse(plan_json(npt_plan()));
  const auto refused = [&](auto edit, std::string_view field, std::string_view what) {
    nlohmann::ordered_json json = good;
    edit(json);
    return throws_error_with([&] { plan_from_json(json.dump(2), "m.json"); },
                             {"m.json", field, what});
  };
  EXPECT_TRUE(refused([](auto& j) { j["shard_size"] = 0; }, "shard_size", "got 0"));
  EXPECT_TRUE(refused([](auto& j) { j["splits"][1]["name"] = "../../etc"; }, "splits[1].name",
                      "letters, digits"));
  EXPECT_TRUE(refused([](auto& j) { j["splits"][2]["name"] = "train"; }, "splits[2].name",
                      "repeats train"));
  EXPECT_TRUE(refused([](auto& j) { j["splits"][0]["identities"][0][1] = 31; },
                      "splits[0].identities", "inside [0, 30)"));
  EXPECT_TRUE(refused([](auto& j) { j["splits"][0]["poses"] = j.parse("[[5, 6]]"); },
                      "splits[0].poses", "at least 2 ids"));
  EXPECT_TRUE(refused([](auto& j) { j["splits"][2]["poses"] = j.parse("[[600, 800], [0, 200]]"); },
                      "splits[2].poses", "ascending, disjoint"));
  EXPECT_TRUE(refused([](auto& j) { j["splits"][0]["triplets"] = 0; }, "triplets", "got 0"));
  EXPECT_TRUE(refused([](auto& j) { j["poses"] = 801; }, "ranges", "supply 800 poses"));
  EXPECT_TRUE(refused([](auto& j) { j["identities"] = 1; }, "identities", "got 1"));
}

}  // namespace
}  // namespace smplsynth::dataset
