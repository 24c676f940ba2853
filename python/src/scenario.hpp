#pragma once
// mgcd.Scenario: a parsed, checked packing scenario (io::Scenario), from a TOML file, TOML text
// or a dict with the TOML's keys. Immutable once made; shared by the simulations built from it.

#include <pybind11/pybind11.h>

#include <memory>

#include "mgcd/io/scenario.hpp"

namespace mgcd::python {

namespace py = pybind11;

struct PyScenario {
  std::shared_ptr<const io::Scenario> scenario;
};

void bind_scenario(py::module_& m);

}  // namespace mgcd::python
