// DIR/dataset.h5: one file that opens the whole dataset. For every split it holds HDF5 virtual
// datasets (/train/identity/vertices, ...) spanning the split's shards in sample order, plus a
// copy of the topology (/faces) and the plan. The shards must stay beside it.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "smplsynth/dataset/manifest.hpp"

namespace smplsynth::dataset {

// Writes DIR/dataset.h5 (atomically) over `shards`, which must be complete; shapes and dtypes
// are taken from each split's first shard.
void write_index_file(const std::filesystem::path& dir, const Manifest& manifest);

// What is wrong with DIR/dataset.h5 against `manifest`, for `splits`: its root must hold
// /faces and a group per split of the manifest's shards, nothing else; a split's group the
// identity/, pose/ and target/ datasets of its first shard, each a virtual dataset mapping
// exactly the manifest's shards of the split in order (file names, row ranges), each shard
// holding its rows with the virtual dataset's dtype and row shape. One line per problem
// ("/train/identity/vertices: source 1 is ..., expected ..."); empty when there is none. Error
// when dataset.h5 or a shard cannot be read, or maps a file outside the folder (io::hdf5).
std::vector<std::string> index_problems(const std::filesystem::path& dir, const Manifest& manifest,
                                        const std::vector<std::string>& splits);

}  // namespace smplsynth::dataset
