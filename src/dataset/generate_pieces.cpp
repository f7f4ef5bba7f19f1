// The pieces of a scaled-out run (docs/scale-out.md): a job-array task writes the shards of its
// --shard-range, an MPI rank writes its static share; each records its shards only in its own
// DIR/pieces/ file, so that no two processes ever write the same file.
#include <algorithm>
#include <nlohmann/json.hpp>

#include "generate_steps.hpp"
#include "piece_records.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/assemble.hpp"
#include "smplsynth/dataset/schema.hpp"

namespace smplsynth::dataset {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// What sibling pieces create before their first record is on disk: split folders and pieces/.
bool holds_only_pieces_files(const fs::path& dir, const Plan& plan) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const bool split_folder =
        entry.is_directory(error) &&
        std::any_of(plan.splits.begin(), plan.splits.end(),
                    [&](const SplitPlan& split) { return split.name == name; });
    if (name != kPiecesFolder && !split_folder) return false;
  }
  return true;
}

// A job-array piece shares the folder with its siblings: their records of the same plan are
// expected there (and are candidates to keep with --resume); anything else is refused.
Manifest prepare_piece_output(const Plan& plan, const GenerateOptions& options) {
  const fs::path& dir = options.out;
  const std::string where = "`out` " + dir.string();
  if (options.force)
    fail("`force`",
         "cannot be combined with `shard_range`: the pieces of a job share the folder "
         "(empty it before the job instead)");
  create_output_folder(dir);

  Manifest manifest = fresh_manifest(plan);
  if (const std::optional<Manifest> old = read_recorded_dataset(dir)) {
    if (old->plan_json != manifest.plan_json)
      fail(where, "holds a dataset of another plan (" +
                      first_difference(old->plan_json, manifest.plan_json) +
                      " differs); a piece never replaces it (empty the folder first)");
    if (old->complete && !options.resume)
      fail(where, "already holds this dataset (complete); pass `resume` to keep its shards");
    manifest.shards = old->shards;
  } else if (!holds_only_pieces_files(dir, plan)) {
    fail(where, "is not empty and holds no smplsynth dataset; choose an empty folder");
  }
  return manifest;
}

struct PieceOutcome {
  GenerateResult result;
  Manifest piece;  // the record of the shards made or kept
};

// Makes the shards of `range`, recording them in the piece's own record after each one made (so
// that the record of an earlier run stays whole until this run has something to add).
PieceOutcome write_piece(const Plan& plan, const body::Model& model, const GenerateOptions& options,
                         const ShardRange& range, const Manifest& earlier) {
  const std::vector<ShardSpan> all = plan_shards(plan);
  SMPLSYNTH_CHECK(0 <= range.first && range.first <= range.last &&
                  range.last <= static_cast<std::int64_t>(all.size()));
  const fs::path record_path = piece_record_path(options.out, range);
  std::error_code error;
  fs::create_directories(record_path.parent_path(), error);
  if (error)
    fail(record_path.parent_path().string(), "cannot create the folder (" + error.message() + ")");
  PieceOutcome outcome{{}, fresh_manifest(plan)};
  const std::span<const ShardSpan> spans(all.begin() + range.first, all.begin() + range.last);
  outcome.result =
      write_shards(plan, model, options, spans, earlier, [&](const ShardRecord& record, bool made) {
        outcome.piece.shards.push_back(record);
        if (made) write_manifest(record_path, outcome.piece);
      });
  write_manifest(record_path, outcome.piece);  // with the kept shards too
  return outcome;
}

// The message of whatever `work` throws; empty when it succeeds. A rank must reach the next
// collective whatever happens, so nothing may escape past it.
std::string failure_of(const std::function<void()>& work) {
  try {
    work();
  } catch (const std::exception& error) {
    return error.what();
  }
  return {};
}

// Every rank's failure, "rank 1 of 3: reason; rank 2 of 3: reason"; empty when none failed.
std::string failed_ranks(const std::vector<std::string>& failures) {
  std::string text;
  for (std::size_t rank = 0; rank < failures.size(); ++rank) {
    if (failures[rank].empty()) continue;
    if (!text.empty()) text += "; ";
    text += "rank " + std::to_string(rank) + " of " + std::to_string(failures.size()) + ": " +
            failures[rank];
  }
  return text;
}

// A rank's report to rank 0: its failure (empty if none), its counts and its shards' records.
std::string report_of(const std::string& failure, const PieceOutcome& outcome) {
  const GenerateResult& r = outcome.result;
  return Json{{"failure", failure},
              {"counts", {r.total, r.written, r.kept, r.bytes}},
              {"piece", manifest_json(outcome.piece)}}
      .dump();
}

}  // namespace

GenerateResult generate_piece(const Plan& plan, const body::Model& model,
                              const GenerateOptions& options) {
  const Manifest earlier = prepare_piece_output(plan, options);
  return write_piece(plan, model, options, *options.shard_range, earlier).result;
}

GenerateResult generate_across_ranks(const Plan& plan, const body::Model& model,
                                     const GenerateOptions& options) {
  Communicator& ranks = *options.ranks;
  const std::string where = options.out.string();
  // 1. Rank 0 checks the folder (and with --force empties it) before any rank writes.
  std::string failure;
  if (ranks.rank() == 0) failure = failure_of([&] { prepare_output(plan, options); });
  const std::string unprepared = failed_ranks(ranks.all_gather(failure));
  if (!unprepared.empty()) {
    if (ranks.rank() == 0) fail(where, unprepared);
    return {};
  }
  // 2. Each rank makes its share, keeping with --resume what any earlier run recorded.
  const std::int64_t shards = static_cast<std::int64_t>(plan_shards(plan).size());
  PieceOutcome mine{{}, fresh_manifest(plan)};
  failure = failure_of([&] {
    const Manifest earlier =
        options.resume ? read_recorded_dataset(options.out).value_or(Manifest{}) : Manifest{};
    mine = write_piece(plan, model, options, piece_of(shards, ranks.rank(), ranks.size()), earlier);
    if (mine.result.interrupted) fail(where, "interrupted");
  });
  // 3. Rank 0 gathers every rank's checksums and, when all succeeded, finishes the dataset.
  const std::vector<std::string> reports = ranks.all_gather(report_of(failure, mine));
  if (ranks.rank() != 0) return mine.result;
  std::vector<std::string> failures;
  Manifest manifest = fresh_manifest(plan);
  GenerateResult job;
  for (std::size_t rank = 0; rank < reports.size(); ++rank) {
    const Json report = Json::parse(reports[rank]);
    failures.push_back(report.at("failure").get<std::string>());
    const std::vector<std::int64_t> counts = report.at("counts");
    job.total += counts[0];
    job.written += counts[1];
    job.kept += counts[2];
    job.bytes += counts[3];
    const Manifest piece = parse_manifest(report.at("piece").get<std::string>(),
                                          "rank " + std::to_string(rank) + "'s report");
    // The shares are contiguous and in rank order, so this is plan order.
    manifest.shards.insert(manifest.shards.end(), piece.shards.begin(), piece.shards.end());
  }
  if (const std::string failed = failed_ranks(failures); !failed.empty())
    fail(where, failed + "; no manifest.json written (the ranks' shards are kept for `resume`)");
  finish_dataset(options.out, manifest);
  return job;
}

}  // namespace smplsynth::dataset
