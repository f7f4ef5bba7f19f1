// The guards that keep a read of an HDF5 file to what smplsynth trusts, private to io: no
// external link, external storage or virtual source leads out of the file (but to the files
// beside it, where it was opened with Sources::kFilesBesideIt), and no dataset's layout reaches
// libhdf5's decoder before its bytes are checked (hdf5_format.hpp). io/hdf5.cpp calls them
// around its opens; the byte-level checks themselves, which call no HDF5, are io/hdf5_format.cpp.
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <string>

#include "smplsynth/io/hdf5.hpp"

namespace smplsynth::io::hdf5 {

// Before H5Fopen parses the file at `path`: it is a regular file (not a FIFO or a device) with
// HDF5's signature, whose superblock and global heaps are sound. Error naming it otherwise.
void check_file_before_open(const std::filesystem::path& path);

// Makes HDF5 refuse every external link on the paths it follows with `access` (the access
// property list of an open, kept by HDF5 with what it opens), and forgets any refusal before.
// Error naming `where` when it cannot.
void refuse_external_links(hid_t access, const std::string& where);

// Error naming `where` and the link when HDF5 has refused an external link on this thread since
// refuse_external_links (an open that failed for it, or a look-up on the way); HDF5's error
// stack is cleared then.
void fail_if_link_refused(const std::string& where);

// Before H5Dopen2 decodes the layout of dataset `name` of `parent` (opened with `access`): its
// virtual mapping list, read from the file's bytes, must be sound. Error naming `where` (the
// dataset) otherwise. Nothing is checked when `name` is not a dataset.
void check_layout_before_open(hid_t parent, const std::string& name, hid_t access,
                              const std::string& where);

// Error naming `where` when `dataset` stores its values in an external file (H5Pset_external).
void refuse_external_storage(hid_t dataset, const std::string& where);

// Error naming the dataset when it is virtual in a file whose values must be its own
// (Sources::kThisFile), or maps a source outside the folder of its file.
void refuse_foreign_sources(const Dataset& dataset, Sources sources);

}  // namespace smplsynth::io::hdf5
