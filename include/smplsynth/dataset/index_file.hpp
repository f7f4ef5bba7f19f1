// DIR/dataset.h5: one file that opens the whole dataset. For every split it holds HDF5 virtual
// datasets (/train/identity/vertices, ...) spanning the split's shards in sample order, plus a
// copy of the topology (/faces) and the plan. The shards must stay beside it.
#pragma once
#include <filesystem>
#include <vector>

#include "smplsynth/dataset/manifest.hpp"

namespace smplsynth::dataset {

// Writes DIR/dataset.h5 (atomically) over `shards`, which must be complete; shapes and dtypes
// are taken from each split's first shard.
void write_index_file(const std::filesystem::path& dir, const Manifest& manifest);

}  // namespace smplsynth::dataset
