// HDF5 files through the C API (HDF5 1.10), in small RAII types: a File owns its file handle, a
// Group or Dataset its object handle. Every failure throws Error naming the file, the object
// path and what was being done, with HDF5's own innermost message; HDF5 never prints to stderr.
//
// A file read is never a way to other files: external links (and user-defined links) are
// refused, as are datasets whose values HDF5 would take from an external file (H5Pset_external)
// and virtual datasets, except in a file opened with Sources::kFilesBesideIt, whose virtual
// datasets may map files named relative to its folder (no absolute path, no '..', no '%').
//
// What smplsynth writes is reproducible: object modification times are not recorded and the
// file format bounds are fixed (1.8 objects, readable by h5py and HDF5 ≥ 1.8; virtual datasets
// need ≥ 1.10), so the same calls in the same order give the same bytes.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/io/ndarray.hpp"

namespace smplsynth::io::hdf5 {

// Storage of a new dataset. Shapes are row-major; dimension 0 is the sample axis.
struct DatasetOptions {
  std::vector<std::int64_t> chunk{};  // empty: contiguous storage
  int deflate_level = 0;              // 0: none; 1..9: the shuffle filter, then deflate (gzip)
};

// One piece of a virtual dataset: rows [0, rows) of `dataset` in `file` appear at rows
// [first_row, first_row + rows) of the virtual one. `file` is as stored: a relative name is
// looked up relative to the directory of the file holding the virtual dataset.
struct VirtualSource {
  std::string file;
  std::string dataset;  // absolute object path, "/identity/vertices"
  std::int64_t first_row = 0;
  std::int64_t rows = 0;
  bool operator==(const VirtualSource&) const = default;
};

// Where the datasets of a file being read may take their values from: the file itself only, or
// also the files beside it that its virtual datasets name.
enum class Sources { kThisFile, kFilesBesideIt };

// An attribute value as smplsynth stores them: UTF-8 string, 64-bit integer or double.
struct AttributeValue {
  enum class Kind { kString, kInteger, kReal } kind = Kind::kString;
  std::string text{};
  std::int64_t integer = 0;
  double real = 0.0;
};

class Dataset;

namespace detail {
// An owned HDF5 identifier (hid_t) and the function that closes it (H5Gclose, H5Dclose, …).
class OwnedId {
 public:
  using Close = int (*)(std::int64_t);
  OwnedId() = default;
  OwnedId(std::int64_t id, Close close) : id_(id), close_(close) {}
  OwnedId(OwnedId&& other) noexcept;
  OwnedId& operator=(OwnedId&& other) noexcept;
  OwnedId(const OwnedId&) = delete;
  OwnedId& operator=(const OwnedId&) = delete;
  ~OwnedId();
  std::int64_t get() const { return id_; }
  std::int64_t release();

 private:
  std::int64_t id_ = -1;
  Close close_ = nullptr;
};
}  // namespace detail

// An object that carries attributes and children: a group (or the file's root group "/").
class Group {
 public:
  // "file.h5:/identity", used in messages.
  const std::string& where() const { return where_; }

  Group create_group(std::string_view name);
  Group open_group(std::string_view name) const;
  bool has(std::string_view name) const;
  std::vector<std::string> children() const;  // names of the members, sorted

  // dtype: kFloat32, kFloat64, kInt32, kInt64, kUInt8 or kUInt32.
  Dataset create_dataset(std::string_view name, DType dtype, std::span<const std::int64_t> shape,
                         const DatasetOptions& options = {});
  // A virtual dataset of this dtype and shape mapping the sources' rows (HDF5 ≥ 1.10).
  Dataset create_virtual_dataset(std::string_view name, DType dtype,
                                 std::span<const std::int64_t> shape,
                                 std::span<const VirtualSource> sources);
  Dataset open_dataset(std::string_view name) const;

  void set_attribute(std::string_view name, std::string_view value);
  void set_attribute(std::string_view name, std::int64_t value);
  void set_attribute(std::string_view name, double value);
  bool has_attribute(std::string_view name) const;
  std::vector<std::string> attribute_names() const;  // in creation order
  // Error naming the attribute when it is missing or of another kind.
  AttributeValue attribute(std::string_view name) const;
  std::string string_attribute(std::string_view name) const;
  std::int64_t integer_attribute(std::string_view name) const;
  double real_attribute(std::string_view name) const;

 private:
  friend class File;
  friend class Dataset;
  Group(std::int64_t id, std::string where, Sources sources);
  detail::OwnedId id_;
  std::string where_;
  Sources sources_;
};

// A dataset: a typed array stored in the file, read and written whole or by rows (dimension 0).
class Dataset {
 public:
  const std::string& where() const { return where_; }
  // Error when the stored type is not one of DType's numeric types.
  DType dtype() const;
  std::vector<std::int64_t> shape() const;
  std::vector<std::int64_t> chunk() const;  // empty when not chunked
  int deflate_level() const;                // 0 when not compressed
  bool shuffled() const;                    // the shuffle filter is on
  bool is_virtual() const;
  // The mappings of a virtual dataset, in order (empty when it is not virtual). Error when one is
  // not whole rows of its virtual dataset taken from the whole of a source of the same row shape:
  // smplsynth makes no other.
  std::vector<VirtualSource> virtual_sources() const;

  // Writes rows [first_row, first_row + rows) from C-order `bytes` of dtype(), where rows is
  // bytes.size() / (row size). Error when they do not fit the dataset.
  void write_rows(std::int64_t first_row, std::span<const std::byte> bytes);
  template <class T, std::size_t N>
  void write_rows(std::int64_t first_row, std::span<T, N> values) {
    write_rows(first_row, std::as_bytes(values));
  }
  // Rows [first_row, first_row + rows) as a C-order array of the stored dtype.
  NdArray read_rows(std::int64_t first_row, std::int64_t rows) const;
  NdArray read() const;

  // Group-like attributes on the dataset.
  void set_attribute(std::string_view name, std::string_view value);
  void set_attribute(std::string_view name, double value);
  std::optional<double> real_attribute(std::string_view name) const;

 private:
  friend class Group;
  Dataset(std::int64_t id, std::string where);
  detail::OwnedId id_;
  std::string where_;
};

// An open HDF5 file. Close it explicitly to see write errors; the destructor closes quietly.
class File {
 public:
  enum class Mode { kRead, kReadWrite };
  // Creates (truncating) a file for writing.
  static File create(const std::filesystem::path& path);
  // Opens an existing file; Error naming it when it is missing or not HDF5.
  static File open(const std::filesystem::path& path, Mode mode = Mode::kRead,
                   Sources sources = Sources::kThisFile);
  // True when the file starts with the HDF5 signature. Error naming it when it is not a regular
  // file (a FIFO would block the read) or does not exist.
  static bool is_hdf5(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  Group root() const;
  // Writes every buffer to the operating system and closes; throws on a write error.
  void close();

 private:
  File(std::int64_t id, std::filesystem::path path, Sources sources);
  detail::OwnedId id_;
  std::filesystem::path path_;
  Sources sources_;
};

}  // namespace smplsynth::io::hdf5
