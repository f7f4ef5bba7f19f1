// The bytes of an HDF5 file, read by smplsynth before libhdf5 parses them: the structures where
// libhdf5 1.10 trusts a damaged file too far (hdf5_fuzz found a hang, a 3 GB allocation and a
// buffer overflow there). Nothing here calls the HDF5 library; io/hdf5_guards.cpp calls these
// checks before libhdf5 opens a file or a dataset (and io/hdf5.cpp has_signature).
//
// File addresses are byte offsets: smplsynth reads only files whose superblock is at byte 0, and
// libhdf5 takes every address relative to where it found the superblock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace smplsynth::io::hdf5::format {

// The sizes, in bytes, of file addresses and of lengths, as the superblock declares them.
struct Sizes {
  std::size_t addresses = 8;
  std::size_t lengths = 8;
};

// True when `head` starts with the HDF5 signature.
bool has_signature(std::span<const std::byte> head);

// The superblock's sizes, checked against the ones HDF5 writes; Error naming `where` otherwise.
// `head`: at least the file's first 16 bytes.
Sizes check_superblock(std::span<const std::byte> head, const std::string& where);

// Every global heap collection in `file` (found by its signature) walks to its end; Error
// naming `where` and the heap otherwise.
void check_global_heaps(std::span<const std::byte> file, const std::string& where,
                        const Sizes& sizes);

// The layout of the dataset whose object header is at byte `header`: when it is virtual, its
// mapping list (a global heap object) must hold exactly its entries, every name and selection
// inside its bounds, and carry its checksum. Error naming `where` (the dataset) otherwise.
void check_virtual_layout(std::span<const std::byte> file, const Sizes& sizes, std::uint64_t header,
                          const std::string& where);

// Bob Jenkins's lookup3 hash (hashlittle) of `bytes`: HDF5's checksum of its metadata.
std::uint32_t lookup3(std::span<const std::byte> bytes, std::uint32_t seed = 0);

}  // namespace smplsynth::io::hdf5::format
