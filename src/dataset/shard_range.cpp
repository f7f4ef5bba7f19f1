#include "smplsynth/dataset/shard_range.hpp"

#include <charconv>
#include <cstdlib>
#include <optional>

#include "smplsynth/core/error.hpp"

namespace smplsynth::dataset {
namespace {

constexpr std::string_view kOption = "`shard_range`";

std::optional<std::int64_t> parse_count(std::string_view text) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 0) return std::nullopt;
  return value;
}

ShardRange checked_piece(std::int64_t shards, std::optional<std::int64_t> k,
                         std::optional<std::int64_t> n, std::string_view where,
                         std::string_view text) {
  if (!k || !n || *n < 1 || *k >= *n)
    fail(where, "expected piece K/N with 0 <= K < N, got \"" + std::string(text) + "\"");
  return piece_of(shards, *k, *n);
}

// SLURM_ARRAY_TASK_ID counts from the --array's first index, which need not be 0.
ShardRange slurm_piece(std::int64_t shards) {
  const auto variable = [](const char* name) -> std::optional<std::string_view> {
    const char* value = std::getenv(name);
    if (value == nullptr || *value == '\0') return std::nullopt;
    return std::string_view(value);
  };
  const auto id = variable("SLURM_ARRAY_TASK_ID");
  const auto count = variable("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count)
    fail(std::string(kOption) + " slurm",
         "expected SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT in the environment (a Slurm "
         "job array)");
  const auto min = variable("SLURM_ARRAY_TASK_MIN");
  const std::optional<std::int64_t> first =
      min ? parse_count(*min) : std::optional<std::int64_t>{0};
  const std::optional<std::int64_t> task = parse_count(*id);
  std::optional<std::int64_t> k;
  if (first && task && *task >= *first) k = *task - *first;
  const std::string shown = "SLURM_ARRAY_TASK_ID=" + std::string(*id) +
                            (min ? " SLURM_ARRAY_TASK_MIN=" + std::string(*min) : "") +
                            " SLURM_ARRAY_TASK_COUNT=" + std::string(*count);
  return checked_piece(shards, k, parse_count(*count), std::string(kOption) + " slurm", shown);
}

}  // namespace

ShardRange piece_of(std::int64_t shards, std::int64_t k, std::int64_t n) {
  return {shards * k / n, shards * (k + 1) / n};
}

ShardRange parse_shard_range(std::string_view text, std::int64_t shards) {
  if (text == "slurm") return slurm_piece(shards);
  if (const std::size_t slash = text.find('/'); slash != std::string_view::npos)
    return checked_piece(shards, parse_count(text.substr(0, slash)),
                         parse_count(text.substr(slash + 1)), kOption, text);
  const std::size_t colon = text.find(':');
  const std::optional<std::int64_t> first =
      colon == std::string_view::npos ? std::nullopt : parse_count(text.substr(0, colon));
  const std::optional<std::int64_t> last =
      colon == std::string_view::npos ? std::nullopt : parse_count(text.substr(colon + 1));
  if (!first || !last || *first >= *last || *last > shards)
    fail(kOption, "expected A:B (shards A to B-1) with 0 <= A < B <= " + std::to_string(shards) +
                      " (the plan's shards), K/N or slurm; got \"" + std::string(text) + "\"");
  return {*first, *last};
}

std::string to_string(const ShardRange& range) {
  return std::to_string(range.first) + ":" + std::to_string(range.last);
}

}  // namespace smplsynth::dataset
