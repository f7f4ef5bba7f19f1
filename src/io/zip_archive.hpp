// The one owner of libzip handles: every libzip error becomes an Error here, nowhere else.
#pragma once

#include <zip.h>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace smplsynth::io::detail {

// A zip archive opened for reading, from a file or from bytes in memory.
class ZipReader {
 public:
  static ZipReader open_file(const std::filesystem::path& path);
  // `bytes` must outlive the reader.
  static ZipReader open_memory(std::span<const std::byte> bytes, std::string where);
  ZipReader(ZipReader&& other) noexcept;
  ZipReader& operator=(ZipReader&&) = delete;
  ~ZipReader();

  std::size_t size() const;
  std::string name(std::size_t index) const;
  // The member's uncompressed bytes. CRC is checked; a member whose claimed or actual size is
  // out of proportion to its compressed size (a zip bomb or a corrupt header) is refused.
  std::vector<std::byte> read(std::size_t index) const;
  const std::string& where() const { return where_; }

 private:
  ZipReader(zip_t* archive, std::string where) : archive_(archive), where_(std::move(where)) {}
  zip_t* archive_;
  std::string where_;
};

// A zip archive being written. Nothing appears at `path` until commit() succeeds: libzip writes
// a temporary file beside it and renames it into place, so a failure leaves no partial file.
class ZipWriter {
 public:
  explicit ZipWriter(const std::filesystem::path& path);
  ZipWriter(const ZipWriter&) = delete;
  ZipWriter& operator=(const ZipWriter&) = delete;
  ~ZipWriter();

  // Adds a member; `bytes` must stay alive until commit(). Members get a fixed timestamp so the
  // archive's bytes depend only on its contents.
  void add(const std::string& name, std::span<const std::byte> bytes, bool deflate);
  // Adds the whole of file `source` as a member, read at commit(): members larger than memory.
  void add_file(const std::string& name, const std::filesystem::path& source, bool deflate);
  void commit();

 private:
  // Takes ownership of `source` (freed here on failure); sets the fixed timestamp.
  void add_source(const std::string& name, zip_source_t* source, bool deflate);
  zip_t* archive_ = nullptr;
  std::string where_;
};

}  // namespace smplsynth::io::detail
