// What io/hdf5.cpp (the RAII types over HDF5's C API) and io/hdf5_guards.cpp (the checks around
// its opens) share of that API, private to io: HDF5's failures as Error, with the library's own
// innermost message, and its temporary handles closed on scope exit. Defined in io/hdf5.cpp.
#pragma once

#include <hdf5.h>

#include <string_view>

namespace smplsynth::io::hdf5 {

// Error naming `where` and what it was `doing`, with HDF5's innermost message (its error stack
// is cleared).
[[noreturn]] void fail_hdf5(std::string_view where, std::string_view doing);

// fail_hdf5 when `status` is HDF5's failure (negative).
void check(herr_t status, std::string_view where, std::string_view doing);

// A temporary HDF5 handle (dataspace, datatype, property list, attribute) closed on scope exit.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle(hid_t id, std::string_view where, std::string_view doing) : id_(id) {
    if (id_ < 0) fail_hdf5(where, doing);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { Close(id_); }
  hid_t get() const { return id_; }

 private:
  hid_t id_;
};
using Space = Handle<H5Sclose>;
using Type = Handle<H5Tclose>;
using Plist = Handle<H5Pclose>;
using Attribute = Handle<H5Aclose>;

}  // namespace smplsynth::io::hdf5
