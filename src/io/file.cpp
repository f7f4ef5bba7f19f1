#include "smplsynth/io/file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "smplsynth/core/error.hpp"

namespace smplsynth::io {

namespace {

std::ifstream open_regular_file(const std::filesystem::path& path) {
  std::error_code status;
  if (!std::filesystem::is_regular_file(path, status))
    fail(path.string(),
         std::filesystem::exists(path, status) ? "not a regular file" : "no such file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
    fail(path.string(), std::string("cannot open for reading (") + std::strerror(errno) + ")");
  return in;
}

std::vector<std::byte> read_prefix(std::ifstream& in, const std::filesystem::path& path,
                                   std::size_t limit) {
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path.string(), "cannot determine the file size");
  std::vector<std::byte> bytes(std::min(static_cast<std::size_t>(size), limit));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (in.gcount() != static_cast<std::streamsize>(bytes.size())) fail(path.string(), "read error");
  return bytes;
}

}  // namespace

std::vector<std::byte> read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in = open_regular_file(path);
  return read_prefix(in, path, static_cast<std::size_t>(-1));
}

std::vector<std::byte> read_file_head(const std::filesystem::path& path, std::size_t count) {
  std::ifstream in = open_regular_file(path);
  return read_prefix(in, path, count);
}

}  // namespace smplsynth::io
