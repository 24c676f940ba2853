// The extension module mgcd._mgcd; the package mgcd (python/mgcd/__init__.py) re-exports it.
#include <pybind11/pybind11.h>

#include "detect.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/io/error.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_mgcd, m) {
  m.doc() = "mgcd: multigrid contact detection and DEM packings (C++ core).";
  m.attr("__version__") = MGCD_VERSION;
  // io's errors (a bad scenario, checkpoint or file) name the file, line and key: ValueError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mgcd::io::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("hardware_threads", &mgcd::par::hardware_threads, "Hardware threads of this machine.");
  mgcd::python::bind_detect(m);
  mgcd::python::bind_scenario(m);
  mgcd::python::bind_simulation(m);
}
