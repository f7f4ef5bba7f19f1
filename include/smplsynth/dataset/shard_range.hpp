// Which shards one process of a scaled-out run writes (docs/scale-out.md). Shards are numbered
// 0..S-1 in plan_shards order (split by split, each split's shards in order); a range is the
// half-open [first, last) of those numbers. MPI ranks and job-array pieces both get one.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace smplsynth::dataset {

struct ShardRange {
  std::int64_t first = 0, last = 0;  // shards [first, last)
  bool contains(std::int64_t shard) const { return first <= shard && shard < last; }
  bool operator==(const ShardRange&) const = default;
};

// Piece k of n of `shards` shards: the static, deterministic division into n contiguous ranges
// whose sizes differ by at most one. A piece may be empty when n > shards.
ShardRange piece_of(std::int64_t shards, std::int64_t k, std::int64_t n);

// The value of --shard-range for a plan of `shards` shards:
//   "A:B"    shards [A, B), 0 ≤ A < B ≤ shards;
//   "K/N"    piece_of(shards, K, N), 0 ≤ K < N;
//   "slurm"  piece SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN (0 if unset) of
//   SLURM_ARRAY_TASK_COUNT.
// Error naming --shard-range (or the variable) and what was expected.
ShardRange parse_shard_range(std::string_view text, std::int64_t shards);

// "A:B", as --shard-range takes it.
std::string to_string(const ShardRange& range);

}  // namespace smplsynth::dataset
