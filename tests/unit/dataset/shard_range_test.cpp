// The division of shards into pieces and the --shard-range syntax.
#include "smplsynth/dataset/shard_range.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "support/test_data.hpp"

namespace smplsynth::dataset {
namespace {

using testing::throws_error_with;

TEST(ShardRange, PiecesCoverEveryShardOnceInOrder) {
  for (std::int64_t shards : {1, 5, 12, 100})
    for (std::int64_t n : {1, 2, 3, 7}) {
      std::int64_t next = 0;
      for (std::int64_t k = 0; k < n; ++k) {
        const ShardRange piece = piece_of(shards, k, n);
        EXPECT_EQ(piece.first, next) << shards << " shards, piece " << k << "/" << n;
        EXPECT_LE(piece.last - piece.first, shards / n + 1);
        next = piece.last;
      }
      EXPECT_EQ(next, shards);
    }
}

TEST(ShardRange, ParsesTheThreeForms) {
  EXPECT_EQ(parse_shard_range("2:5", 12), (ShardRange{2, 5}));
  EXPECT_EQ(parse_shard_range("1/3", 12), (ShardRange{4, 8}));
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  EXPECT_EQ(parse_shard_range("slurm", 12), (ShardRange{8, 12}));
  unsetenv("SLURM_ARRAY_TASK_MIN");
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
}

TEST(ShardRange, BadRangesNameTheOptionAndWhatWasExpected) {
  for (const char* bad : {"5:3", "0:13", "x", "1:", "-1:2", "2:2"})
    EXPECT_TRUE(throws_error_with([&] { parse_shard_range(bad, 12); },
                                  {"`shard_range`", "expected A:B", "<= 12", bad}));
  for (const char* bad : {"3/3", "1/0", "a/3"})
    EXPECT_TRUE(throws_error_with([&] { parse_shard_range(bad, 12); },
                                  {"`shard_range`", "expected piece K/N with 0 <= K < N", bad}));
  EXPECT_TRUE(throws_error_with([] { parse_shard_range("slurm", 12); },
                                {"`shard_range` slurm", "SLURM_ARRAY_TASK_ID"}));
  setenv("SLURM_ARRAY_TASK_ID", "4", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  EXPECT_TRUE(throws_error_with([] { parse_shard_range("slurm", 12); },
                                {"`shard_range` slurm", "SLURM_ARRAY_TASK_ID=4"}));
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
}

}  // namespace
}  // namespace smplsynth::dataset
