#include "support/hostile_hdf5.hpp"

#include <hdf5.h>

#include <stdexcept>

namespace smplsynth::testing {
namespace {

// The HDF5 file `path` opened for writing; throws when HDF5 fails (a broken test setup).
class WritableFile {
 public:
  explicit WritableFile(const std::filesystem::path& path)
      : id_(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {
    if (id_ < 0) throw std::runtime_error("cannot open " + path.string() + " for writing");
  }
  WritableFile(const WritableFile&) = delete;
  WritableFile& operator=(const WritableFile&) = delete;
  ~WritableFile() { H5Fclose(id_); }
  hid_t get() const { return id_; }

 private:
  hid_t id_;
};

void expect_ok(herr_t status, const std::string& doing) {
  if (status < 0) throw std::runtime_error("HDF5 failed to " + doing);
}

}  // namespace

void put_external_link(const std::filesystem::path& file, const std::string& object,
                       const std::string& target_file, const std::string& target_object) {
  const WritableFile writable(file);
  if (H5Lexists(writable.get(), object.c_str(), H5P_DEFAULT) > 0)
    expect_ok(H5Ldelete(writable.get(), object.c_str(), H5P_DEFAULT), "delete " + object);
  expect_ok(H5Lcreate_external(target_file.c_str(), target_object.c_str(), writable.get(),
                               object.c_str(), H5P_DEFAULT, H5P_DEFAULT),
            "link " + object);
}

void add_externally_stored_dataset(const std::filesystem::path& file, const std::string& name,
                                   const std::string& external_file) {
  const WritableFile writable(file);
  const hsize_t count = 4;
  const hid_t space = H5Screate_simple(1, &count, nullptr);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  expect_ok(H5Pset_external(plist, external_file.c_str(), 0, count * 4), "store externally");
  const hid_t dataset = H5Dcreate2(writable.get(), name.c_str(), H5T_STD_I32LE, space, H5P_DEFAULT,
                                   plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  if (dataset < 0) throw std::runtime_error("cannot create " + name);
  H5Dclose(dataset);
}

}  // namespace smplsynth::testing
