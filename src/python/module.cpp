// `import smplsynth`: the library in-process for Python (docs/python.md). This file only wires the
// parts (bindings.hpp) and the thread count, as src/cli/main.cpp wires the subcommands.
#include <pybind11/pybind11.h>

#include <string>

#include "bindings.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/core/version.hpp"

PYBIND11_MODULE(smplsynth, m) {
  namespace python = smplsynth::python;
  m.doc() =
      "smplsynth: SMPL bodies, pose-range tables, dataset triplets made on demand and the "
      "NPT network, in-process (docs/python.md)";
  m.attr("__version__") = std::string(smplsynth::version());
  python::bind_errors(m);
  m.def("set_threads", &smplsynth::set_thread_count, pybind11::arg("threads"),
        "Threads of the parallel work that this Python thread starts next (0: all cores; "
        "`--threads`). DataLoader workers get 1 from torch.");
  m.def("threads", &smplsynth::thread_count, "The thread count the next call will use.");
  // A forked child (multiprocessing, DataLoader workers) has only the forking thread: its
  // OpenMP threads end first, so that the child's first call starts its own (and the parent's
  // next call starts new ones) instead of waiting for ever on threads that were not copied.
  pybind11::module_::import("os").attr("register_at_fork")(
      pybind11::arg("before") = pybind11::cpp_function(&smplsynth::end_waiting_threads));
  python::bind_body(m);
  python::bind_ranges(m);
  python::bind_triplets(m);
  python::bind_transfer(m);
}
