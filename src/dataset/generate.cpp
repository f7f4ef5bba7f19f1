#include "smplsynth/dataset/generate.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "generate_steps.hpp"
#include "piece_records.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/serial_worker.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/core/version.hpp"
#include "smplsynth/dataset/assemble.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/mesh_tree.hpp"
#include "smplsynth/dataset/samples.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/dataset/shard_writer.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::dataset {
namespace {

namespace fs = std::filesystem;

// Samples per forward pass and per write: bounds the memory (≈ 16 MB for SMPL) while keeping
// the batched forward pass efficient.
constexpr std::int64_t kBlock = 64;

}  // namespace

std::string first_difference(const std::string& a, const std::string& b) {
  const nlohmann::ordered_json x = nlohmann::ordered_json::parse(a, nullptr, false);
  const nlohmann::ordered_json y = nlohmann::ordered_json::parse(b, nullptr, false);
  if (x.is_discarded() || y.is_discarded() || !x.is_object() || !y.is_object()) return "plan";
  for (const auto& [key, value] : x.items())
    if (!y.contains(key) || y.at(key) != value) return key;
  for (const auto& [key, value] : y.items())
    if (!x.contains(key)) return key;
  return "plan";
}

namespace {

// Files of an earlier dataset that --force replaces: only names smplsynth writes.
void remove_known_files(const fs::path& dir, const Manifest& old) {
  std::error_code ignored;
  for (const ShardRecord& shard : old.shards)
    fs::remove(dir / shard.file, ignored);
  fs::remove(dir / kIndexName, ignored);
  fs::remove(dir / kManifestName, ignored);
  remove_piece_records(dir);
}

bool is_empty_folder(const fs::path& dir) {
  std::error_code ignored;
  return fs::is_empty(dir, ignored);
}

}  // namespace

Manifest fresh_manifest(const Plan& plan) {
  Manifest manifest;
  manifest.generator = std::string(generator_name());
  manifest.command = plan.command;
  manifest.plan_json = plan_json(plan);
  manifest.layout = plan.layout;
  return manifest;
}

void create_output_folder(const fs::path& dir) {
  const std::string where = "`out` " + dir.string();
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_directory(dir, error))
    fail(where, "exists and is not a folder");
  fs::create_directories(dir, error);
  if (error) fail(where, "cannot create the folder (" + error.message() + ")");
}

Manifest prepare_output(const Plan& plan, const GenerateOptions& options) {
  const fs::path& dir = options.out;
  const std::string where = "`out` " + dir.string();
  create_output_folder(dir);
  std::error_code error;

  Manifest manifest = fresh_manifest(plan);
  std::optional<Manifest> old;
  bool recorded = false;  // a manifest or piece record exists, readable or not
  try {
    old = read_recorded_dataset(dir);
    recorded = old.has_value();
  } catch (const Error&) {
    if (!options.force) throw;
    recorded = true;
  }
  if (recorded) {
    const bool same_plan = old && old->plan_json == manifest.plan_json;
    if (same_plan && options.resume) {
      manifest.shards = old->shards;
      return manifest;
    }
    if (!options.force) {
      if (same_plan)
        fail(where, std::string("already holds this dataset (") +
                        (old->complete ? "complete" : "incomplete") +
                        "); pass `resume` to finish it or `force` to make it again");
      fail(where, "holds a dataset of another plan (" +
                      first_difference(old->plan_json, manifest.plan_json) +
                      " differs); it is never overwritten without `force`");
    }
    if (old) remove_known_files(dir, *old);
    fs::remove(dir / kManifestName, error);
    remove_piece_records(dir);
  } else if (!is_empty_folder(dir) && !options.force) {
    fail(where, options.resume ? "has no manifest.json to resume from"
                               : "is not empty and holds no smplsynth dataset; choose an empty "
                                 "folder or pass `force`");
  }
  return manifest;
}

namespace {

// The earlier record of this shard when its file is still whole: the same name, span and bytes.
std::optional<ShardRecord> keepable(const fs::path& dir, const Manifest& earlier,
                                    const ShardSpan& span) {
  for (const ShardRecord& record : earlier.shards) {
    if (record.file != span.file) continue;
    std::error_code error;
    if (record.first_sample != span.first_sample || record.num_samples != span.count ||
        !fs::is_regular_file(dir / record.file, error))
      return std::nullopt;
    if (sha256_file(dir / record.file) != record.sha256) return std::nullopt;
    return record;
  }
  return std::nullopt;
}

}  // namespace

GenerateResult write_shards(const Plan& plan, const body::Model& model,
                            const GenerateOptions& options, std::span<const ShardSpan> spans,
                            const Manifest& earlier, const ShardRecorded& recorded) {
  const fs::path& dir = options.out;
  GenerateResult result;
  for (const ShardSpan& span : spans)
    result.total += span.count;
  SampleMaker maker(plan, model);
  // The writer and publisher threads (HDF5's copies, SHA-256) need about one core: the forward
  // pass is done sooner on the others than with every thread contending for every core
  // (docs/performance.md: ~1,900 against ~1,680 triplets/s on 2 cores).
  const ScopedThreadCount compute_threads(std::max(1, thread_count() - 1));
  // The samples are made here while a worker thread writes the blocks before them: a ring of
  // three blocks, at most two of them waiting to be written.
  std::array<SampleBlock, 3> blocks;
  std::size_t next_block = 0;
  // A third thread hashes, syncs and publishes each closed shard while the next is written.
  std::shared_ptr<ShardWriter> writer;  // touched only by the writer thread's tasks
  SerialWorker publisher_thread;
  SerialWorker writer_thread;  // declared last: its tasks use everything above
  for (const ShardSpan& span : spans) {
    if (options.stop && options.stop->load()) {
      result.interrupted = true;
      break;
    }
    if (options.resume) {
      if (std::optional<ShardRecord> kept = keepable(dir, earlier, span)) {
        writer_thread.submit([&, kept = *kept] {
          publisher_thread.submit([&recorded, kept] { recorded(kept, false); });
        });
        result.kept += span.count;
        if (options.progress) options.progress(span.count);
        continue;
      }
    }
    // 1. Make the shard's samples block by block; the worker writes them into NAME.partial.
    const fs::path path = dir / span.file;
    writer_thread.submit([&, path, span] {
      std::error_code error;
      fs::create_directories(path.parent_path(), error);
      if (error)
        fail(path.parent_path().string(), "cannot create the folder (" + error.message() + ")");
      fs::remove(path, error);
      writer = std::make_shared<ShardWriter>(path, plan, span, maker, model.arrays().faces);
    });
    for (std::int64_t first = 0; first < span.count; first += kBlock) {
      const std::int64_t count = std::min(kBlock, span.count - first);
      writer_thread.wait_until_at_most(blocks.size() - 1);
      SampleBlock& block = blocks[next_block++ % blocks.size()];
      maker.make(*span.split, span.first_sample + first, count, block);
      writer_thread.submit([&writer, &block] { writer->write(block); });
      if (options.progress) options.progress(count);
    }
    // 2. Publish it and record it.
    writer_thread.submit([&, path, span] {
      writer->close();
      publisher_thread.wait_until_at_most(0);  // one shard waits to be published at a time
      publisher_thread.submit([&, path, span, closed = std::move(writer)] {
        ShardRecord record{span.file, span.split->name, span.index, span.first_sample, span.count,
                           0,         closed->commit()};
        record.bytes = static_cast<std::int64_t>(fs::file_size(path));
        result.bytes += record.bytes;
        result.written += span.count;
        recorded(record, true);
      });
    });
  }
  writer_thread.finish();
  publisher_thread.finish();
  return result;
}

namespace {

// One process makes every shard, recording each in manifest.json as it is published.
GenerateResult generate_shards(const Plan& plan, const body::Model& model,
                               const GenerateOptions& options) {
  const fs::path manifest_path = options.out / kManifestName;
  const Manifest earlier = prepare_output(plan, options);
  Manifest manifest = earlier;
  manifest.shards.clear();
  manifest.complete = false;
  write_manifest(manifest_path, manifest);

  const std::vector<ShardSpan> spans = plan_shards(plan);
  const GenerateResult result =
      write_shards(plan, model, options, spans, earlier, [&](const ShardRecord& record, bool made) {
        manifest.shards.push_back(record);
        if (made) write_manifest(manifest_path, manifest);
      });
  if (!result.interrupted) finish_dataset(options.out, manifest);
  return result;
}

GenerateResult generate_mesh_tree(const Plan& plan, const body::Model& model,
                                  const GenerateOptions& options) {
  const fs::path& dir = options.out;
  Manifest manifest = prepare_output(plan, options);
  manifest.shards.clear();
  manifest.complete = false;
  write_manifest(dir / kManifestName, manifest);

  const MeshTreeResult tree =
      write_mesh_tree(plan, model, dir, options.resume, options.stop, options.progress);
  GenerateResult result{tree.total, tree.written, tree.kept, tree.bytes, tree.interrupted, {}};
  if (tree.interrupted) return result;
  manifest.files = tree.total;
  manifest.complete = true;
  write_manifest(dir / kManifestName, manifest);
  return result;
}

// The rejections in the finished manifest, by the process that wrote it. A piece of a job array
// leaves them to `smplsynth manifest`, which does not know them: they are then in no manifest.
void record_rejections(const GenerateOptions& options, const std::vector<std::int64_t>& redrawn) {
  if (options.shard_range || (options.ranks && options.ranks->rank() != 0)) return;
  const fs::path path = options.out / kManifestName;
  if (!fs::exists(path)) return;
  Manifest manifest = read_manifest(path);
  manifest.poses_redrawn = redrawn;
  write_manifest(path, manifest);
}

}  // namespace

GenerateResult generate_dataset(const Plan& plan, const body::Model& model,
                                const GenerateOptions& options) {
  const bool scaled_out = options.shard_range || (options.ranks && options.ranks->size() > 1);
  // Every check of the plan against the model (its betas, its joints, the tables the authors'
  // streams can draw) before the folder is touched: a plan refused here leaves no manifest.json.
  std::vector<std::int64_t> redrawn = SampleMaker(plan, model).redrawn();
  // Two runs into one folder shared their .partial names and left shards verify rejects.
  create_output_folder(options.out);
  const io::FolderLock lock(
      options.out, scaled_out ? io::FolderLock::Mode::kShared : io::FolderLock::Mode::kExclusive);
  if (is_mesh_tree(plan.layout) && scaled_out)
    fail("`layout` " + std::string(to_string(plan.layout)),
         "is made by one process; `shard_range` and mpirun need `layout` h5");
  GenerateResult result = naming_memory("`out` " + options.out.string(), "making the dataset", [&] {
    if (is_mesh_tree(plan.layout)) return generate_mesh_tree(plan, model, options);
    if (options.ranks && options.ranks->size() > 1)
      return generate_across_ranks(plan, model, options);
    if (options.shard_range) return generate_piece(plan, model, options);
    return generate_shards(plan, model, options);
  });
  if (plan.reject_intersecting) {
    result.poses_redrawn = redrawn;
    record_rejections(options, redrawn);
  }
  return result;
}

}  // namespace smplsynth::dataset
