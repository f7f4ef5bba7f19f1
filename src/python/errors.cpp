// The one place where the library's errors become Python exceptions.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "smplsynth/core/error.hpp"

namespace smplsynth::python {

// smplsynth::Error (bad input: a shape, a value, a file the command refuses, a plan option) becomes
// smplsynth.Error, a ValueError, with the command's message ("model.npz: posedirs: expected
// (6890,3,207), got (6890,3,200)"). The module's own argument checks throw smplsynth::Error too,
// so every bad input raises the same type. OutOfMemory (memory ran out while reading or making
// something it names) becomes smplsynth.OutOfMemory, a MemoryError; other C++ exceptions keep
// pybind11's mapping (std::bad_alloc → MemoryError, ...).
void bind_errors(py::module_& m) {
  py::register_exception<Error>(m, "Error", PyExc_ValueError);
  // Registered last so that it is tried first: an OutOfMemory is also an Error.
  py::register_exception<OutOfMemory>(m, "OutOfMemory", PyExc_MemoryError);
}

}  // namespace smplsynth::python
