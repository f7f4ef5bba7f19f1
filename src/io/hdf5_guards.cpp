#include "hdf5_guards.hpp"

#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "hdf5_c_api.hpp"
#include "hdf5_format.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::io::hdf5 {
namespace {

// The external link HDF5 was about to follow when refuse_external_link stopped it, for the error.
// Not the callback's own data pointing at a local of the open: HDF5 keeps a copy of the access
// list, callback and data pointer included, with what it opened (H5Dget_access_plist hands it
// back; later HDF5 releases open a virtual dataset's sources with it when its rows are read), so
// the callback may run after the open has returned, when such a local would be gone. A thread's
// opens are its own, and this outlives them all.
thread_local std::string refused_link;

// Called by HDF5 before it opens the file of an external link anywhere on a path (a soft link
// may lead through one); refusing keeps every read inside the file that was opened.
herr_t refuse_external_link(const char*, const char*, const char* file, const char* object,
                            unsigned*, hid_t, void*) {
  refused_link = std::string(file) + ":" + object;
  return -1;
}

// The name the file holding `object` was opened or created by.
std::string file_name(hid_t object, const std::string& where) {
  const ssize_t size = H5Fget_name(object, nullptr, 0);
  if (size < 0) fail_hdf5(where, "cannot name its file");
  std::string name(static_cast<std::size_t>(size), '\0');
  if (H5Fget_name(object, name.data(), name.size() + 1) < 0)
    fail_hdf5(where, "cannot name its file");
  return name;
}

// Why a virtual dataset's source file name leads out of the folder of the file holding it (an
// absolute path, '..', a printf-like pattern HDF5 would expand), or nullopt when it stays there.
std::optional<std::string> outside_reason(const std::string& file) {
  const std::filesystem::path path(file);
  if (path.empty()) return "an empty file name";
  if (path.is_absolute()) return "an absolute path";
  for (const std::filesystem::path& part : path)
    if (part == "..") return "a path through '..'";
  if (file.find('%') != std::string::npos) return "a file name pattern ('%')";
  return std::nullopt;
}

}  // namespace

// Checked from one mapping of the file, before libhdf5 reads any of it.
void check_file_before_open(const std::filesystem::path& path) {
  const std::string where = path.string();
  const MappedFile file(path);  // refuses FIFOs and devices
  const std::span<const std::byte> bytes = file.bytes();
  if (bytes.size() < 16 || !format::has_signature(bytes)) fail(where, "not an HDF5 file");
  format::check_global_heaps(bytes, where, format::check_superblock(bytes, where));
}

void refuse_external_links(hid_t access, const std::string& where) {
  check(H5Pset_elink_cb(access, refuse_external_link, nullptr), where,
        "cannot guard against external links");
  refused_link.clear();
}

void fail_if_link_refused(const std::string& where) {
  if (refused_link.empty()) return;
  H5Eclear2(H5E_DEFAULT);
  fail(where, "an external link to " + refused_link +
                  ": smplsynth follows no link out of the file it reads");
}

// libhdf5 1.10 decodes a virtual dataset's mapping list trusting the ranks and counts in it (a
// damaged one overflowed a buffer: format::check_virtual_layout), so the file's bytes are read
// for it here: from the disk, after a flush when the file is open for writing. Reading where the
// header is (H5Oget_info) decodes no layout; when it fails, the open that follows says why.
void check_layout_before_open(hid_t parent, const std::string& name, hid_t access,
                              const std::string& where) {
  H5O_info_t info;
  if (H5Oget_info_by_name2(parent, name.c_str(), &info, H5O_INFO_BASIC, access) < 0 ||
      info.type != H5O_TYPE_DATASET)
    return;
  unsigned intent = 0;
  {
    const Handle<H5Fclose> file(H5Iget_file_id(parent), where, "cannot find its file");
    check(H5Fget_intent(file.get(), &intent), where, "cannot read how its file is open");
  }
  if ((intent & H5F_ACC_RDWR) != 0)
    check(H5Fflush(parent, H5F_SCOPE_LOCAL), where, "cannot write its file");
  const MappedFile file(file_name(parent, where));
  const std::span<const std::byte> bytes = file.bytes();
  if (bytes.size() < 16) return;  // H5Dopen2 will not find it either
  format::check_virtual_layout(bytes, format::check_superblock(bytes, where), info.addr, where);
}

// A dataset's values must come from its own file: external storage is read by HDF5 from any
// file the dataset names.
void refuse_external_storage(hid_t dataset, const std::string& where) {
  const Plist plist(H5Dget_create_plist(dataset), where, "cannot read the creation properties");
  const int count = H5Pget_external_count(plist.get());
  if (count < 0) fail_hdf5(where, "cannot read the external storage");
  if (count == 0) return;
  char name[256] = "";
  off_t offset = 0;
  hsize_t size = 0;
  check(H5Pget_external(plist.get(), 0, sizeof name, name, &offset, &size), where,
        "cannot read the external storage");
  fail(where, "stores its values in the external file '" + std::string(name) +
                  "': smplsynth reads values only from the file itself");
}

void refuse_foreign_sources(const Dataset& dataset, Sources sources) {
  const std::vector<VirtualSource> mapped = dataset.virtual_sources();
  if (mapped.empty()) return;
  if (sources == Sources::kThisFile)
    fail(dataset.where(), "a virtual dataset (its rows come from " + mapped.front().file + ":" +
                              mapped.front().dataset + "): expected its values in the file itself");
  for (const VirtualSource& source : mapped)
    if (const std::optional<std::string> reason = outside_reason(source.file))
      fail(dataset.where(), "a virtual dataset mapping " + source.file + ":" + source.dataset +
                                ", " + *reason +
                                ": expected a file named relative to the folder "
                                "of the file holding it");
}

}  // namespace smplsynth::io::hdf5
