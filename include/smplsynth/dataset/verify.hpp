// Checking a generated dataset: schema, counts, finite values, checksums, and a bit-for-bit
// regeneration of some of its samples.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::dataset {

struct VerifyOptions {
  std::int64_t regenerate = 8;  // samples (h5) or meshes (npt-obj) to remake and compare
  std::uint64_t pick_seed = 0;  // which ones: RandomStream(pick_seed, "verify", k)
};

struct VerifyReport {
  std::vector<std::string> problems;  // each names the file, the dataset or sample, and what
  std::int64_t files = 0;             // shards or OBJ files checked
  std::int64_t samples = 0;           // samples checked for schema and finite values
  std::int64_t regenerated = 0;       // samples remade and compared
  bool ok() const { return problems.empty(); }
};

// `model_path` must be the model the dataset was made with (its SHA-256 is compared); the
// dataset's manifest must be readable (else Error).
VerifyReport verify_dataset(const std::filesystem::path& dir,
                            const std::filesystem::path& model_path, const VerifyOptions& options);

}  // namespace smplsynth::dataset
