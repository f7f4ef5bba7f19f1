#include "smplsynth/dataset/manifest.hpp"

#include <gtest/gtest.h>

#include "smplsynth/dataset/plan.hpp"
#include "support/test_data.hpp"

namespace smplsynth::dataset {
namespace {

using testing::throws_error_with;

Manifest small_manifest() {
  PlanRequest request;
  request.identities = 3;
  request.ranges = {"npt-code:4"};
  request.triplets = 5;
  request.shard_size = 4;
  const Plan plan = make_plan(request);
  Manifest manifest;
  manifest.generator = "smplsynth test";
  manifest.command = "smplsynth generate --ranges npt-code:4 --identities 3";
  manifest.plan_json = plan_json(plan);
  manifest.layout = Layout::kH5;
  manifest.complete = true;
  manifest.shards = {{"train/shard-00000.h5", "train", 0, 0, 4, 1000, std::string(64, 'a')},
                     {"train/shard-00001.h5", "train", 1, 4, 1, 300, std::string(64, 'b')}};
  return manifest;
}

TEST(DatasetManifest, RoundTripsThroughItsJson) {
  const Manifest manifest = small_manifest();
  const Manifest back = parse_manifest(manifest_json(manifest), "m.json");
  EXPECT_EQ(manifest_json(back), manifest_json(manifest));
  ASSERT_EQ(back.shards.size(), 2u);
  EXPECT_EQ(back.shards[1].first_sample, 4);
  EXPECT_EQ(plan_json(plan_from_json(back.plan_json, "m.json")), manifest.plan_json);
}

// --force deletes the files a manifest lists, so a record may only name a shard of its split.
TEST(DatasetManifest, RecordsNamingOtherFilesAreRefused) {
  const auto refused = [](auto edit, std::string_view what) {
    Manifest manifest = small_manifest();
    edit(manifest.shards[0]);
    return throws_error_with([&] { parse_manifest(manifest_json(manifest), "m.json"); },
                             {"m.json", "shards", what});
  };
  EXPECT_TRUE(refused([](ShardRecord& r) { r.file = "../../etc/passwd"; }, "SPLIT/shard-NNNNN.h5"));
  EXPECT_TRUE(
      refused([](ShardRecord& r) { r.file = "train/shard-00001.h5"; }, "its split and index"));
  EXPECT_TRUE(refused(
      [](ShardRecord& r) {
        r.split = "../x";
        r.file = "../x/shard-00000.h5";
      },
      "SPLIT/shard-NNNNN.h5"));
  EXPECT_TRUE(refused([](ShardRecord& r) { r.num_samples = 0; }, "at least 1"));
  EXPECT_TRUE(refused([](ShardRecord& r) { r.sha256 = "xyz"; }, "64 lowercase hexadecimal"));
  EXPECT_TRUE(
      throws_error_with([] { parse_manifest("{\"format\": 3}", "m.json"); }, {"m.json", "format"}));
}

}  // namespace
}  // namespace smplsynth::dataset
