#include "scenario.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <string>

namespace mgcd::python {

namespace {

PyScenario parse(const std::string& text, const std::string& source,
                 const std::filesystem::path& base_dir) {
  return PyScenario{
      std::make_shared<const io::Scenario>(io::parse_scenario(text, source, base_dir))};
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario", R"doc(
A packing scenario, parsed and checked once (README "Scenario files" lists every key, its unit
and default). Make one with Scenario.load(path), Scenario.from_toml(text) or
Scenario.from_dict(d); a bad key, type or value is a ValueError naming the source, line and key.
)doc")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            if (!std::filesystem::exists(path)) {
              PyErr_SetString(PyExc_FileNotFoundError,
                              ("scenario file '" + path.string() + "' does not exist").c_str());
              throw py::error_already_set();
            }
            return PyScenario{std::make_shared<const io::Scenario>(io::load_scenario(path))};
          },
          py::arg("path"), "Reads and checks a scenario TOML file.")
      .def_static("from_toml", &parse, py::arg("text"), py::arg("source") = "<text>",
                  py::arg("base_dir") = std::filesystem::path("."),
                  "Parses scenario TOML text; `source` names it in messages, relative "
                  "[initial] files are found from `base_dir`.")
      .def_static(
          "from_dict",
          [](const py::dict& d, const std::filesystem::path& base_dir) {
            const std::string text =
                py::module_::import("mgcd._scenario_dict").attr("to_toml")(d).cast<std::string>();
            return parse(text, "<dict>", base_dir);
          },
          py::arg("d"), py::arg("base_dir") = std::filesystem::path("."),
          "A scenario from a dict with the TOML's keys, e.g. {'seed': 2, 'species': [{'radius': "
          "0.05, 'count': 500}], 'run': {'total_steps': 2000}}. Integers must be int.")
      .def_property_readonly(
          "source", [](const PyScenario& s) { return s.scenario->source.string(); },
          "The file (or '<text>', '<dict>') it came from.")
      .def_property_readonly(
          "hash", [](const PyScenario& s) { return io::hash_hex(s.scenario->physics_hash); },
          "The physics hash '0x…' (summary.json scenario_hash, checkpoints).")
      .def_property_readonly(
          "canonical", [](const PyScenario& s) { return s.scenario->canonical; },
          "The normalised physics text the hash is taken of.")
      .def_property_readonly("seed", [](const PyScenario& s) { return s.scenario->seed; })
      .def_property_readonly(
          "threads", [](const PyScenario& s) { return s.scenario->threads; },
          "The scenario's `threads` (0: not set).")
      .def_property_readonly(
          "dt", [](const PyScenario& s) { return s.scenario->params.dt; }, "Time step (s).")
      .def_property_readonly("growing_steps",
                             [](const PyScenario& s) { return s.scenario->params.growing_steps; })
      .def_property_readonly("total_steps",
                             [](const PyScenario& s) { return s.scenario->params.total_steps; })
      .def_property_readonly(
          "below_top", [](const PyScenario& s) { return s.scenario->measure.below_top; },
          "Eq. 17: the plane's depth under the bed's top (m).")
      .def_property_readonly("output_folder",
                             [](const PyScenario& s) { return s.scenario->output.folder; })
      .def("__repr__", [](const PyScenario& s) {
        return "<mgcd.Scenario '" + s.scenario->source.string() + "' " +
               io::hash_hex(s.scenario->physics_hash) + ">";
      });
}

}  // namespace mgcd::python
