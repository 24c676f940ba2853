#pragma once
// mgcd.Simulation: a DEM packing run (dem::Simulation) built from a Scenario as mgcd-pack builds
// it, so that the same scenario and step count give the same state hash as mgcd-pack's
// summary.json.
//
// Stepping releases the GIL in chunks of at most ~20 ms of steps; between chunks (whole steps
// only) it checks for signals (Ctrl-C raises KeyboardInterrupt with the state intact) and
// reports progress. One caller at a time: a second thread stepping the same object is refused.

#include <pybind11/pybind11.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "mgcd/dem/simulation.hpp"
#include "scenario.hpp"

namespace mgcd::python {

namespace py = pybind11;

class PySimulation {
 public:
  /// A fresh run from the scenario's initial state.
  PySimulation(PyScenario scenario, std::optional<int> threads);
  /// A run resumed from a checkpoint written for the same scenario (ValueError otherwise).
  PySimulation(PyScenario scenario, const std::filesystem::path& checkpoint,
               std::optional<int> threads);

  /// Up to `steps` steps (all remaining when nullopt); returns how the run stands ("running",
  /// "step limit", "settled"); raises SimulationError when it blew up.
  std::string advance(std::optional<std::uint64_t> steps, py::handle progress,
                      std::uint64_t progress_every);

  void save_checkpoint(const std::filesystem::path& path, bool overwrite) const;

  [[nodiscard]] const dem::Simulation& sim() const noexcept { return sim_; }
  [[nodiscard]] dem::Simulation& sim() noexcept { return sim_; }
  [[nodiscard]] const PyScenario& scenario() const noexcept { return scenario_; }

 private:
  void report(py::handle progress, double steps_per_second) const;

  PyScenario scenario_;
  std::optional<int> threads_;
  dem::Simulation sim_;
  bool busy_ = false;  ///< A call is stepping (read and written with the GIL held).
};

void bind_simulation(py::module_& m);

}  // namespace mgcd::python
