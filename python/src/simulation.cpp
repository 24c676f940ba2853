#include "simulation.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/bed_density.hpp"
#include "mgcd/dem/measures.hpp"
#include "mgcd/io/checkpoint.hpp"

namespace mgcd::python {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kChunk = std::chrono::milliseconds(20);  // longest stretch without the GIL

std::optional<int> run_threads(const PyScenario& sc, std::optional<int> threads) {
  if (thread_arg(threads)) return threads;
  if (sc.scenario->threads > 0) return sc.scenario->threads;
  return std::nullopt;
}

dem::SimulationState checked_state(const io::Scenario& sc, const std::filesystem::path& path) {
  io::Checkpoint ck = io::load_checkpoint(path);
  if (ck.scenario_hash != sc.physics_hash)
    throw py::value_error(fmt::format(
        "checkpoint '{}' belongs to another scenario (its hash {}, '{}' has {}): resume with the "
        "scenario that wrote it",
        path.string(), io::hash_hex(ck.scenario_hash), sc.source.string(),
        io::hash_hex(sc.physics_hash)));
  return std::move(ck.state);
}

/// A run that blew up (mgcd.SimulationError).
class SimulationBlowUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Docstrings made at binding time, kept for the module's lifetime.
const char* keep_doc(std::string text) {
  static std::deque<std::string> docs;
  return docs.emplace_back(std::move(text)).c_str();
}

const char* stage_name(dem::Stage s) { return s == dem::Stage::kGrowing ? "growing" : "settling"; }

/// A read-only NumPy view of `rows` x `cols` values of T at `data` (cols == 0: 1-D), kept alive
/// by `owner`.
template <class T>
py::array view(const T* data, std::size_t rows, std::size_t cols, py::handle owner) {
  py::array a =
      cols == 0 ? py::array_t<T>({static_cast<py::ssize_t>(rows)}, data, owner)
                : py::array_t<T>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)},
                                 data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array vec3_view(const std::vector<dem::Vec3d>& v, py::handle owner) {
  return view(v.empty() ? nullptr : v.front().data(), v.size(), 3, owner);
}

template <class T>
py::array scalar_view(const std::vector<T>& v, py::handle owner) {
  return view(v.data(), v.size(), 0, owner);
}

py::dict step_dict(const dem::Simulation& sim) {
  const dem::StepStats& s = sim.last_step();
  py::dict d;
  d["step"] = sim.step_count();
  d["time"] = sim.time();
  d["stage"] = stage_name(sim.stage());
  d["kinetic_energy"] = s.kinetic_translational + s.kinetic_rotational;
  d["kinetic_translational"] = s.kinetic_translational;
  d["kinetic_rotational"] = s.kinetic_rotational;
  d["elastic_energy"] = sim.elastic_energy();
  d["contacts"] = s.contacts;
  d["wall_contacts"] = s.wall_contacts;
  d["listed_pairs"] = s.listed_pairs;
  d["max_overlap"] = s.max_overlap;
  d["max_overlap_ratio"] = s.max_overlap_ratio;
  d["max_speed"] = s.max_speed;
  d["rebuilt"] = s.rebuilt;
  return d;
}

py::dict contacts_dict(const dem::Simulation& sim) {
  const std::vector<dem::ContactRecord> c = sim.contacts();
  auto i = new_array<std::int64_t>(c.size(), 0), j = new_array<std::int64_t>(c.size(), 0);
  auto shift = new_array<std::int8_t>(c.size(), 3);
  auto overlap = new_array<double>(c.size(), 0), force = new_array<double>(c.size(), 0);
  auto pi = i.mutable_data(), pj = j.mutable_data();
  auto ps = shift.mutable_data();
  auto po = overlap.mutable_data(), pf = force.mutable_data();
  for (std::size_t k = 0; k < c.size(); ++k) {
    pi[k] = c[k].i;
    pj[k] = c[k].j == dem::ContactRecord::kWall ? -1 : std::int64_t{c[k].j};
    for (int a = 0; a < 3; ++a) ps[3 * k + a] = c[k].shift[a];
    po[k] = c[k].overlap;
    pf[k] = c[k].normal_force;
  }
  py::dict d;
  d["i"] = i;
  d["j"] = j;
  d["shift"] = shift;
  d["overlap"] = overlap;
  d["normal_force"] = force;
  return d;
}

py::dict density_dict(const dem::Simulation& sim, double below_top) {
  const dem::BedDensity b = dem::bed_density(sim, below_top);
  py::dict d;
  d["value"] = b.bed.density;
  d["top"] = b.bed.top;
  d["plane"] = b.bed.plane;
  d["below_top"] = below_top;
  d["highest_top"] = b.highest_top;
  d["airborne"] = b.airborne;
  return d;
}

py::tuple profile(const dem::Simulation& sim, std::optional<double> dz_arg, double below_top) {
  const auto& r = sim.particles().target_radius;
  const double dz = dz_arg ? *dz_arg : (r.empty() ? 0.0 : *std::max_element(r.begin(), r.end()));
  if (!(dz > 0.0) || !std::isfinite(dz))
    throw py::value_error(fmt::format("dz: {} (expected a positive number)", dz));
  const double top = dem::bed_density(sim, below_top).bed.top;
  // At most 100,000 bins, as in summary.json: a profile finer than that is not a summary.
  const std::size_t bins = std::isfinite(top) && top > 0.0
                               ? static_cast<std::size_t>(std::min(std::ceil(top / dz), 1.0e5))
                               : 0;
  const std::vector<double> phi = dem::density_profile(sim.particles(), sim.box(), dz, bins);
  auto z = new_array<double>(bins, 0), p = new_array<double>(bins, 0);
  for (std::size_t k = 0; k < bins; ++k) {
    z.mutable_data()[k] = static_cast<double>(k) * dz;
    p.mutable_data()[k] = phi[k];
  }
  return py::make_tuple(z, p);
}

}  // namespace

PySimulation::PySimulation(PyScenario scenario, std::optional<int> threads)
    : scenario_(std::move(scenario)),
      threads_(run_threads(scenario_, threads)),
      sim_(scenario_.scenario->params, io::make_initial_state(*scenario_.scenario)) {}

PySimulation::PySimulation(PyScenario scenario, const std::filesystem::path& checkpoint,
                           std::optional<int> threads)
    : scenario_(std::move(scenario)),
      threads_(run_threads(scenario_, threads)),
      sim_(scenario_.scenario->params, checked_state(*scenario_.scenario, checkpoint)) {}

std::string PySimulation::advance(std::optional<std::uint64_t> steps, py::handle progress,
                                  std::uint64_t every) {
  if (busy_) throw std::runtime_error("this Simulation is being stepped by another thread");
  busy_ = true;
  struct Idle {
    bool& b;
    ~Idle() { b = false; }
  } idle{busy_};
  const std::uint64_t start = sim_.step_count();
  const std::uint64_t end = steps ? start + *steps : std::numeric_limits<std::uint64_t>::max();
  const Clock::time_point t0 = Clock::now();
  while (!sim_.status().finished() && sim_.step_count() < end) {
    {
      py::gil_scoped_release nogil;
      const CallThreads limit(threads_);
      const Clock::time_point stop = Clock::now() + kChunk;
      do {
        (void)sim_.step();
      } while (!sim_.status().finished() && sim_.step_count() < end &&
               (every == 0 || sim_.step_count() % every != 0) && Clock::now() < stop);
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (every > 0 && sim_.step_count() % every == 0) {
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      report(progress, s > 0.0 ? static_cast<double>(sim_.step_count() - start) / s : 0.0);
    }
  }
  if (sim_.status().end == dem::RunEnd::kError) {
    throw SimulationBlowUp(sim_.status().message);
  }
  return std::string(dem::run_end_name(sim_.status().end));
}

void PySimulation::report(py::handle progress, double steps_per_second) const {
  if (!progress.is_none()) {
    py::dict d = step_dict(sim_);
    d["steps_per_second"] = steps_per_second;
    progress(d);
    return;
  }
  const py::object log = py::module_::import("logging").attr("getLogger")("mgcd");
  const py::object info = py::module_::import("logging").attr("INFO");
  if (!log.attr("isEnabledFor")(info).cast<bool>()) return;
  const dem::StepStats& s = sim_.last_step();
  log.attr("info")(fmt::format(
      "step {} t={:.4g} s {} KE={:.4g} J contacts={} max overlap={:.3g} m, {:.0f} steps/s",
      sim_.step_count(), sim_.time(), stage_name(sim_.stage()),
      s.kinetic_translational + s.kinetic_rotational, s.contacts, s.max_overlap, steps_per_second));
}

void PySimulation::save_checkpoint(const std::filesystem::path& path, bool overwrite) const {
  io::save_checkpoint(path, sim_.state(), scenario_.scenario->physics_hash, overwrite);
}

void bind_simulation(py::module_& m) {
  py::register_exception<SimulationBlowUp>(m, "SimulationError", PyExc_RuntimeError);
  m.attr("SimulationError").attr("__doc__") =
      "The run blew up (a NaN, a particle faster than run.max_speed, an overlap beyond "
      "run.max_overlap_ratio): the message names the step and the particle. The state is kept "
      "as it was at that step.";

  constexpr const char* kViewNote =
      " Read-only NumPy view of the simulation's own memory, valid until the next step (a step "
      "may renumber or reallocate): copy it (np.array(...)) to keep it. Row k is slot k; ids[k] "
      "names the particle there.";
  const auto vec3 = [](auto member) {
    return [member](py::object self) {
      const auto& p = self.cast<const PySimulation&>().sim().particles();
      return vec3_view(p.*member, self);
    };
  };
  const auto scalars = [](auto member) {
    return [member](py::object self) {
      const auto& p = self.cast<const PySimulation&>().sim().particles();
      return scalar_view(p.*member, self);
    };
  };
  using P = dem::ParticleStore;

  py::class_<PySimulation>(m, "Simulation", R"doc(
A DEM packing run of a Scenario: the paper's growing protocol, then settling under gravity,
exactly as mgcd-pack runs it (same scenario and steps: the same state_hash as its summary.json,
for any thread count).

Parameters
----------
scenario : Scenario
threads : int, optional
    Threads for the steps (default: the scenario's `threads`, else all cores).

Stepping releases the GIL; Ctrl-C stops between two steps with KeyboardInterrupt and the state
of the last whole step intact. Progress goes to `progress(dict)` every `progress_every` steps,
or, without a callback, to the `logging` logger "mgcd" at INFO level.
)doc")
      .def(py::init([](const PyScenario& sc, std::optional<int> threads) {
             py::gil_scoped_release nogil;
             return std::make_unique<PySimulation>(sc, threads);
           }),
           py::arg("scenario"), py::arg("threads") = py::none())
      .def_static(
          "resume",
          [](const PyScenario& sc, const std::filesystem::path& checkpoint,
             std::optional<int> threads) {
            py::gil_scoped_release nogil;
            return std::make_unique<PySimulation>(sc, checkpoint, threads);
          },
          py::arg("scenario"), py::arg("checkpoint"), py::arg("threads") = py::none(),
          "Continues a run from its checkpoint (written by save_checkpoint or mgcd-pack), "
          "bitwise as if it had never stopped. ValueError when the checkpoint belongs to "
          "another scenario (its physics hash differs) or is corrupt.")
      .def(
          "step", [](PySimulation& s) { return s.advance(1, py::none(), 0); },
          "One step. Returns the run's state: 'running', 'step limit' or 'settled'; raises "
          "SimulationError when it blew up.")
      .def("run", &PySimulation::advance, py::arg("steps"), py::arg("progress") = py::none(),
           py::arg("progress_every") = 1000,
           "Up to `steps` steps (fewer when the run ends first). Returns as step().")
      .def(
          "run_to_end",
          [](PySimulation& s, py::handle progress, std::uint64_t every) {
            return s.advance(std::nullopt, progress, every);
          },
          py::arg("progress") = py::none(), py::arg("progress_every") = 1000,
          "Steps until run.total_steps, the settled criterion, or an error. Returns as step().")
      .def("save_checkpoint", &PySimulation::save_checkpoint, py::arg("path"),
           py::arg("overwrite") = false,
           "Writes the state (mgcd-pack's checkpoint format, atomically). ValueError when the "
           "file exists and not overwrite.")
      .def_property_readonly("positions", vec3(&P::position),
                             keep_doc(std::string("Centres (N, 3), m.") + kViewNote))
      .def_property_readonly("velocities", vec3(&P::velocity),
                             keep_doc(std::string("Velocities (N, 3), m/s.") + kViewNote))
      .def_property_readonly("angular_velocities", vec3(&P::omega),
                             keep_doc(std::string("Angular velocities (N, 3), rad/s.") + kViewNote))
      .def_property_readonly(
          "forces", vec3(&P::force),
          keep_doc(std::string("Total forces of the last evaluation, gravity included (N, 3), N.") +
                   kViewNote))
      .def_property_readonly("torques", vec3(&P::torque),
                             keep_doc(std::string("Torques (N, 3), N m.") + kViewNote))
      .def_property_readonly(
          "radii", scalars(&P::radius),
          keep_doc(std::string("Current radii (N,), m (below target while growing).") + kViewNote))
      .def_property_readonly("target_radii", scalars(&P::target_radius),
                             keep_doc(std::string("Target radii (N,), m.") + kViewNote))
      .def_property_readonly("ids", scalars(&P::id),
                             keep_doc(std::string("Stable particle ids (N,), uint64.") + kViewNote))
      .def_property_readonly("species", scalars(&P::species),
                             keep_doc(std::string("Species labels (N,), uint32.") + kViewNote))
      .def(
          "contacts", [](const PySimulation& s) { return contacts_dict(s.sim()); },
          "Touching contacts as arrays: i, j (slots as in the views; j = -1 for the floor), "
          "shift (P, 3) int8 (j's periodic image), overlap (m), normal_force (N, > 0 "
          "repulsive, as applied in the last step). New arrays.")
      .def(
          "coordination",
          [](const PySimulation& s) {
            const std::vector<std::uint32_t> c = s.sim().coordination();
            auto a = new_array<std::uint32_t>(c.size(), 0);
            std::copy(c.begin(), c.end(), a.mutable_data());
            return a;
          },
          "Contacts per particle (pairs, plus 1 when touching the floor), by slot.")
      .def(
          "packing_density",
          [](const PySimulation& s, std::optional<double> below_top) {
            return density_dict(s.sim(),
                                below_top.value_or(s.scenario().scenario->measure.below_top));
          },
          py::arg("below_top") = py::none(),
          "Paper Eq. 17 as summary.json's packing_density: the volume fraction from the floor to "
          "a plane `below_top` (default: the scenario's measure.below_top) under the bed's top "
          "(the highest top of the spheres touching a sphere or the floor). A dict: value, top, "
          "plane, below_top, highest_top (all spheres), airborne (spheres without contact above "
          "the bed).")
      .def(
          "density_profile",
          [](const PySimulation& s, std::optional<double> dz) {
            return profile(s.sim(), dz, s.scenario().scenario->measure.below_top);
          },
          py::arg("dz") = py::none(),
          "phi(z): (z_lo, phi) arrays over bins [z_lo, z_lo + dz) from the floor to the bed's "
          "top (dz default: the largest radius), exact sphere-slab volumes.")
      .def_property_readonly(
          "state_hash",
          [](const PySimulation& s) { return io::hash_hex(dem::state_hash(s.sim().state())); },
          "FNV-1a hash '0x…' of the whole state (particles, pair list, "
          "histories): mgcd-pack's summary.json state_hash.")
      .def_property_readonly("step_count",
                             [](const PySimulation& s) { return s.sim().step_count(); })
      .def_property_readonly(
          "time", [](const PySimulation& s) { return s.sim().time(); }, "Simulated time (s).")
      .def_property_readonly(
          "stage", [](const PySimulation& s) { return stage_name(s.sim().stage()); },
          "'growing' or 'settling'.")
      .def_property_readonly(
          "status",
          [](const PySimulation& s) {
            return std::string(dem::run_end_name(s.sim().status().end));
          },
          "'running', 'step limit', 'settled' or 'error'.")
      .def_property_readonly(
          "box",
          [](const PySimulation& s) {
            const dem::PackingBox& b = s.sim().box();
            return py::make_tuple(b.lx, b.ly, b.height);
          },
          "(lx, ly, height) in m: periodic in x and y, floor at z = 0.")
      .def_property_readonly(
          "last_step", [](const PySimulation& s) { return step_dict(s.sim()); },
          "What the last step saw: energies, contacts, overlaps.")
      .def_property_readonly(
          "rebuilds", [](const PySimulation& s) { return s.sim().rebuilds(); },
          "Neighbour-list builds so far.")
      .def_property_readonly(
          "warnings", [](const PySimulation& s) { return s.sim().warnings(); },
          "Warnings found at construction (time step).")
      .def_property_readonly("scenario", [](const PySimulation& s) { return s.scenario(); })
      .def("__len__", [](const PySimulation& s) { return s.sim().particles().size(); });
}

}  // namespace mgcd::python
