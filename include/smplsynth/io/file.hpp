// Whole-file reads with errors that name the file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

namespace smplsynth::io {

std::vector<std::byte> read_file_bytes(const std::filesystem::path& path);

// At most the first `count` bytes (fewer when the file is shorter).
std::vector<std::byte> read_file_head(const std::filesystem::path& path, std::size_t count);

// Flushes the file's data to the disk (fsync). Error naming the file and the reason.
void sync_file(const std::filesystem::path& path);

// Makes a completed `from` appear as `to` durably: fsync `from`, rename it over `to`, fsync the
// folder. Error naming both on failure (`from` is then left for the caller to remove).
void publish_file(const std::filesystem::path& from, const std::filesystem::path& to);

// Makes `path` atomically with a writer of its own: write(`path`.partial), then publish_file. If
// either throws, the partial file is removed and the exception goes on, so `path` is never left
// incomplete (a file format library that writes by name, such as HDF5, fits here).
void write_then_publish(const std::filesystem::path& path,
                        const std::function<void(const std::filesystem::path& partial)>& write);

// Writes `bytes` to `path` atomically: to `path`.partial, then publish_file. A failure (a full
// disk, an unwritable folder) leaves neither a partial file nor a changed `path`.
void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);

}  // namespace smplsynth::io
