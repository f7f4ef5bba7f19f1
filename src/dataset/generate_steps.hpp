// The steps generate_dataset is made of, shared by the single run (generate.cpp) and the pieces
// of a scaled-out one (generate_pieces.cpp).
#pragma once
#include <functional>
#include <span>
#include <string>

#include "smplsynth/dataset/generate.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/shard_writer.hpp"

namespace smplsynth::dataset {

// The first top-level field whose value differs between two plan_json texts ("seed", ...).
std::string first_difference(const std::string& a, const std::string& b);

// Creates --out DIR if needed; Error naming it when it is a file or cannot be made.
void create_output_folder(const std::filesystem::path& dir);

// A manifest of `plan` with no shards yet (complete = false).
Manifest fresh_manifest(const Plan& plan);

// Checks the output folder against the plan (an existing dataset needs --resume or --force;
// --force removes it) and returns what to continue from: with --resume the recorded shards
// are candidates to keep. Writes nothing but removals.
Manifest prepare_output(const Plan& plan, const GenerateOptions& options);

// Called on the publisher thread, in span order, with each shard's record: made = false for a
// shard kept from `earlier` (--resume), true for one just written and renamed into place.
using ShardRecorded = std::function<void(const ShardRecord& record, bool made)>;

// Makes the shards of `spans` in options.out (keeping, with --resume, those `earlier` records
// whose file is still whole). result.total counts the spans' samples. Stops early when
// options.stop is set (result.interrupted).
GenerateResult write_shards(const Plan& plan, const body::Model& model,
                            const GenerateOptions& options, std::span<const ShardSpan> spans,
                            const Manifest& earlier, const ShardRecorded& recorded);

// The pieces of a scaled-out run (docs/scale-out.md).
GenerateResult generate_piece(const Plan& plan, const body::Model& model,
                              const GenerateOptions& options);
GenerateResult generate_across_ranks(const Plan& plan, const body::Model& model,
                                     const GenerateOptions& options);

}  // namespace smplsynth::dataset
