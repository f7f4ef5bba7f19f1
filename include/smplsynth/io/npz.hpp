// numpy .npz archives: a zip of .npy members, stored or deflated.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "smplsynth/io/ndarray.hpp"

namespace smplsynth::io {

// Arrays by name (the member name without ".npy"), sorted by name.
using NpzArrays = std::map<std::string, NdArray>;

// Reads every member. Errors name the file and the member ("model.npz: posedirs.npy: ...").
NpzArrays read_npz(const std::filesystem::path& path);
// The same from bytes in memory; `where` names them in errors.
NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view where);
// Only the members named in `keys` that the archive has (a missing one is not an error: the
// caller says which it needs). The others are not parsed, so members io does not read (numpy's
// bytes "|S7", object arrays: AMASS motion files have both) do not matter.
NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view where,
                         std::span<const std::string_view> keys);

enum class NpzCompression { kStored, kDeflate };

// An .npz written member by member. Small members are added whole; a large one is spooled: its
// elements are appended in parts to a temporary file beside `path` (`path`.KEY.npy.partial), so
// that an archive larger than memory never is in memory (forward's 100,000 bodies: 8 GB of
// vertices). Nothing appears at `path` until commit() succeeds; the spool files are removed
// either way.
class NpzWriter {
 public:
  explicit NpzWriter(std::filesystem::path path,
                     NpzCompression compression = NpzCompression::kStored);
  NpzWriter(const NpzWriter&) = delete;
  NpzWriter& operator=(const NpzWriter&) = delete;
  ~NpzWriter();

  // Member `key`, whole (serialised now: `array` need not outlive the call).
  void add(const std::string& key, const NdArray& array);
  // Opens member `key`, a C-order array of `dtype` and `shape` whose elements follow through
  // append(index, ...) in order. Returns its index.
  std::size_t spool(const std::string& key, DType dtype, std::vector<std::int64_t> shape);
  // The next elements of spooled member `index`; more than its shape holds is an error.
  void append(std::size_t index, std::span<const std::byte> elements);
  template <class T>
  void append(std::size_t index, std::span<const T> elements) {
    append(index, std::as_bytes(elements));
  }
  // Writes `path` atomically; error naming the member when a spool did not get all its elements.
  void commit();

 private:
  struct Spool;
  std::filesystem::path path_;
  NpzCompression compression_;
  std::vector<std::pair<std::string, std::vector<std::byte>>> whole_;  // member name, .npy bytes
  std::vector<std::unique_ptr<Spool>> spools_;
};

// Writes `arrays` to `path` atomically: on failure nothing is left at `path`, and an existing
// file there is untouched. The bytes depend only on the arrays (fixed member timestamps).
void write_npz(const std::filesystem::path& path, const NpzArrays& arrays,
               NpzCompression compression = NpzCompression::kStored);

}  // namespace smplsynth::io
