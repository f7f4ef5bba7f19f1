// The one place where the library's errors become Python exceptions.
#include "errors.hpp"

#include "bindings.hpp"
#include "smplsynth/dataset/plan.hpp"

namespace smplsynth::python {
namespace {

// The exception types, created by bind_errors and owned by the module for the process's life.
PyObject* error_type = nullptr;
PyObject* out_of_memory_type = nullptr;

// A plan request's error worded with the Python call's keywords. Triplets takes the counts under
// their field names; a split's triplet count is its `triplets` option; and the shard size, which
// it does not take (storage does not change a triplet), is generate's default, so a plan that
// needs more shards than allowed has too many triplets.
std::string with_keywords(const dataset::RequestError& e) {
  const std::string& field = e.field();
  if (field.starts_with("splits[") && field.ends_with("].triplets"))
    return join_context("triplets", e.message());
  if (field == "shard_size")
    return join_context("triplets", "more than a plan holds at generate's default shard size (" +
                                        e.message() + ")");
  return e.what();
}

void raise(PyObject* type, std::string_view message) {
  PyErr_SetObject(type, text_of(message).ptr());
}

}  // namespace

py::str text_of(std::string_view text) {
  PyObject* decoded =
      PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "backslashreplace");
  if (decoded == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(decoded);
}

// smplsynth::Error (bad input: a shape, a value, a file the command refuses, a plan option) becomes
// smplsynth.Error, a ValueError, with the command's message ("model.npz: posedirs: expected
// (6890,3,207), got (6890,3,200)"). The module's own argument checks throw smplsynth::Error too,
// so every bad input raises the same type. OutOfMemory (memory ran out while reading or making
// something it names; run_released names the call) becomes smplsynth.OutOfMemory, a MemoryError.
// Other C++ exceptions keep pybind11's mapping.
void bind_errors(py::module_& m) {
  error_type = py::exception<Error>(m, "Error", PyExc_ValueError).release().ptr();
  out_of_memory_type =
      py::exception<OutOfMemory>(m, "OutOfMemory", PyExc_MemoryError).release().ptr();
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      std::rethrow_exception(thrown);
    } catch (const OutOfMemory& e) {  // first: an OutOfMemory is also an Error
      raise(out_of_memory_type, e.what());
    } catch (const dataset::RequestError& e) {
      raise(error_type, with_keywords(e));
    } catch (const Error& e) {
      raise(error_type, e.what());
    }
  });
}

}  // namespace smplsynth::python
