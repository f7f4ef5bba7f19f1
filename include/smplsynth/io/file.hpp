// Whole-file reads with errors that name the file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

namespace smplsynth::io {

std::vector<std::byte> read_file_bytes(const std::filesystem::path& path);

// At most the first `count` bytes (fewer when the file is shorter).
std::vector<std::byte> read_file_head(const std::filesystem::path& path, std::size_t count);

}  // namespace smplsynth::io
