// HDF5 files that point elsewhere, made with the HDF5 C API (io::hdf5 writes neither): an
// external link in place of an object, and a dataset whose values HDF5 reads from another file.
// Virtual datasets with hostile sources need no help: io::hdf5 writes whatever it is given.
#pragma once

#include <filesystem>
#include <string>

namespace smplsynth::testing {

// Replaces (or adds) the object at `object` ("/train/identity/vertices") in the HDF5 file `file`
// with an external link to `target_object` in `target_file`.
void put_external_link(const std::filesystem::path& file, const std::string& object,
                       const std::string& target_file, const std::string& target_object);

// Adds the int32 dataset `name` (4 values; a path from the root, "/identity/raw") to `file`, its
// values stored in `external_file` (H5Pset_external).
void add_externally_stored_dataset(const std::filesystem::path& file, const std::string& name,
                                   const std::string& external_file);

}  // namespace smplsynth::testing
