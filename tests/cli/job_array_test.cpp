// A dataset made in pieces (generate --shard-range, then smplsynth manifest), in-process: the
// same bytes as one run, the Slurm environment, --resume of a piece, and the errors.
#include <gtest/gtest.h>

#include <cstdlib>

#include "cli/run_smplsynth.hpp"
#include "cli/small_plan.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

// The small plan in 5 shards of 2 triplets.
std::vector<std::string> in_shards(const fs::path& out, std::vector<std::string> extra = {}) {
  extra.insert(extra.begin(), {"--shard-size", "2"});
  return small(out, extra);
}

TEST(JobArray, ThreePiecesThenManifestEqualOneRun) {
  ScratchDir dir;
  run_ok(in_shards(dir / "one"));
  for (const char* range : {"0:2", "2:3", "3:5"})
    run_ok(in_shards(dir / "pieces", {"--shard-range", range}));
  EXPECT_FALSE(fs::exists(dir / "pieces/manifest.json"));  // the pieces never write it
  const Result manifest = run_ok({"manifest", (dir / "pieces").string()});
  EXPECT_NE(manifest.out.find("written over 5 shards (10 triplets"), std::string::npos)
      << manifest.out;
  EXPECT_FALSE(fs::exists(dir / "pieces/pieces"));  // the pieces' records are gone
  const auto one = testing::file_digests(dir / "one");
  EXPECT_EQ(one.size(), 7u);  // 5 shards, manifest.json, dataset.h5
  EXPECT_EQ(one, testing::file_digests(dir / "pieces"));
}

TEST(JobArray, SlurmArrayTaskPicksThePiece) {
  ScratchDir dir;
  run_ok(in_shards(dir / "one"));
  const auto one = testing::file_digests(dir / "one");
  setenv("SLURM_ARRAY_TASK_COUNT", "2", 1);
  for (const char* task : {"0", "1"}) {
    setenv("SLURM_ARRAY_TASK_ID", task, 1);
    run_ok(in_shards(dir / "slurm", {"--shard-range", "slurm"}));
  }
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  EXPECT_TRUE(fs::exists(dir / "slurm/pieces/shards-00000-00002.json"));
  EXPECT_TRUE(fs::exists(dir / "slurm/pieces/shards-00002-00005.json"));
  run_ok({"manifest", (dir / "slurm").string()});
  EXPECT_EQ(one, testing::file_digests(dir / "slurm"));
}

TEST(JobArray, ResumedPieceKeepsItsShards) {
  ScratchDir dir;
  run_ok(in_shards(dir / "d", {"--shard-range", "1/2"}));
  const Result again = run_ok(in_shards(dir / "d", {"--shard-range", "1/2", "--resume", "--json"}));
  EXPECT_NE(again.out.find("\"written\":0,\"kept\":6"), std::string::npos) << again.out;
}

TEST(JobArray, ManifestNamesTheMissingShardAndWritesNothing) {
  ScratchDir dir;
  run_ok(in_shards(dir / "d", {"--shard-range", "0:2"}));
  run_ok(in_shards(dir / "d", {"--shard-range", "3:5"}));
  const Result missing = smplsynth({"manifest", (dir / "d").string()});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("d/train/shard-00002.h5: missing (shard 2 of the plan's 5): run the "
                             "piece whose --shard-range holds it; no manifest written"),
            std::string::npos)
      << missing.err;
  EXPECT_FALSE(fs::exists(dir / "d/manifest.json"));
  EXPECT_FALSE(fs::exists(dir / "d/dataset.h5"));

  const Result empty = smplsynth({"manifest", (dir / "nothing").string()});
  EXPECT_EQ(empty.status, 1);
  EXPECT_NE(empty.err.find("holds neither manifest.json nor pieces/"), std::string::npos)
      << empty.err;
}

TEST(JobArray, BadRangesAndCombinationsGiveClearErrors) {
  ScratchDir dir;
  const Result beyond = smplsynth(in_shards(dir / "d", {"--shard-range", "4:6"}));
  EXPECT_EQ(beyond.status, 2);  // bad usage
  EXPECT_NE(beyond.err.find("--shard-range: expected A:B (shards A to B-1) with 0 <= A < B <= 5"),
            std::string::npos)
      << beyond.err;
  const Result force = smplsynth(in_shards(dir / "d", {"--shard-range", "0:1", "--force"}));
  EXPECT_NE(force.err.find("--force: cannot be combined with --shard-range"), std::string::npos)
      << force.err;
  const Result obj =
      smplsynth(in_shards(dir / "obj", {"--shard-range", "0:1", "--layout", "npt-obj"}));
  EXPECT_NE(obj.err.find("--layout npt-obj: is made by one process"), std::string::npos) << obj.err;
  const Result render = smplsynth(in_shards(dir / "r", {"--shard-range", "0:1", "--render"}));
  EXPECT_EQ(render.status, 2);
  EXPECT_NE(render.err.find("--render: needs the whole dataset"), std::string::npos) << render.err;
  // A piece of another plan never mixes into the folder.
  run_ok(in_shards(dir / "mixed", {"--shard-range", "0:1"}));
  const Result other = smplsynth(in_shards(dir / "mixed", {"--shard-range", "1:2", "--seed", "7"}));
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.err.find("holds a dataset of another plan (seed differs)"), std::string::npos)
      << other.err;
}

}  // namespace
}  // namespace smplsynth::cli
