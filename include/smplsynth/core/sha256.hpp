// SHA-256 digests, printed as 64 lowercase hex digits (as `sha256sum` prints them).
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace smplsynth {

std::string sha256_hex(std::span<const std::byte> bytes);

// Digest of a whole file, read in blocks. Throws Error naming the file if it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace smplsynth
