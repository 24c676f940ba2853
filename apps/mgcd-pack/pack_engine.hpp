#pragma once
// What a packing run (PackRun, pack_run.cpp) runs on: its processes (RunGroup: this one
// process, or the ranks of an MPI job) and the simulation over them (PackEngine: a
// dem::Simulation, or one rank's part of a dist::DistributedSimulation, pack_ranks.cpp).
//
// A run over ranks runs the same PackRun on every rank. Its decisions (the step loop, which
// outputs are due) read only what every rank knows alike: the step, the stage, the status and
// the step's figures, which dem combines over the ranks. Functions marked "collective" are
// called by every process in the same order; what needs the whole bed (the packing density, a
// frame, a checkpoint, the summary) goes through them, and only rank 0 writes the run's shared
// files and prints. One process runs exactly as before: its collectives are plain calls.

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app_main.hpp"
#include "mgcd/dem/bed_density.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/checkpoint.hpp"
#include "mgcd/io/scenario.hpp"
#include "mgcd/io/vtk_series.hpp"
#include "pack_options.hpp"
#include "summary.hpp"

namespace mgcd::apps {

class RunGroup {
 public:
  virtual ~RunGroup() = default;
  /// Rank 0, or the one process: writes the run's shared files and prints.
  [[nodiscard]] virtual bool root() const noexcept { return true; }
  [[nodiscard]] virtual int size() const noexcept { return 1; }
  /// Collective: runs f; then, when f threw on any process, rank 0 prints the first failure in
  /// rank order as "mgcd-pack: error: ..." (prefixed "rank K: " when another rank failed) and,
  /// once it is printed, every process throws ReportedElsewhere. One process: f() as it is.
  virtual void together(const std::function<void()>& f) { f(); }
  /// Collective, once per step: the stop signal any process received (0: none).
  [[nodiscard]] virtual int agree_stop(int mine) { return mine; }
  /// Collective: rank 0's `text` on every process.
  [[nodiscard]] virtual std::string from_root(std::string text) { return text; }
  /// An exception that escaped on this process alone, outside together(): a rank prints
  /// "mgcd-pack: error: rank K of N: ..." and ends every rank of the job (the others may be
  /// waiting in a collective), never returning; one process returns (the caller rethrows).
  virtual void fail_alone(const std::exception& /*e*/) {}
};

class PackEngine {
 public:
  virtual ~PackEngine() = default;
  /// The run's figures, alike on every rank: status, step, time, stage, last_step() (all
  /// ranks' figures), rebuilds, params, box; seconds() are this process's.
  [[nodiscard]] virtual const dem::Simulation& sim() const = 0;
  /// Collective: one step.
  virtual void step() = 0;
  /// Ends the run as settled (dem::Simulation::end_settled), on every rank alike.
  virtual void end_settled(std::string message) = 0;
  virtual void reset_seconds() = 0;
  /// Every rank's particles.
  [[nodiscard]] virtual std::uint64_t particles() const = 0;
  /// The start's warnings (time step), of the whole bed; on rank 0.
  [[nodiscard]] virtual const std::vector<std::string>& warnings() const = 0;
  /// The multigrid's level sizes are there to write (levels.json; a run over ranks: rank 0's
  /// detector, once it has built a list). Alike on every rank.
  [[nodiscard]] virtual bool levels_ready() const = 0;
  /// Collective: the Eq. 17 density of the whole bed (on rank 0; unspecified elsewhere).
  [[nodiscard]] virtual dem::BedDensity bed_density(double below_top) = 0;
  /// Collective: the whole state on rank 0, nullptr elsewhere; valid until the next step.
  [[nodiscard]] virtual const dem::SimulationState* whole_state() = 0;
  /// The series options of this process (a rank's piece).
  [[nodiscard]] virtual io::SeriesOptions series_options(io::SeriesOptions o) const { return o; }
  /// Collective: the next frame into `series`.
  virtual void write_frame(io::VtuSeries& series, RunGroup& group) = 0;
  /// Collective: the decomposition's figures for summary.json (nullopt: one process).
  [[nodiscard]] virtual std::optional<RanksRecord> ranks_record() { return std::nullopt; }
};

/// The run's processes: the ranks of the MPI job when mgcd-pack was started by an MPI launcher
/// or given --decomposition, else this process alone. Throws AppError where MPI is wanted but
/// this build has none.
[[nodiscard]] std::unique_ptr<RunGroup> open_group(const PackOptions& o);
/// Collective: the simulation over the group, from the scenario's initial state or from
/// `checkpoint` (read on rank 0). Throws (through together) naming the scenario.
[[nodiscard]] std::unique_ptr<PackEngine> start_engine(RunGroup& group, const PackOptions& o,
                                                       const io::Scenario& sc,
                                                       std::optional<io::Checkpoint>& checkpoint);
/// The one-process start: the scenario's initial state, or the checkpoint's (moved from).
/// Throws AppError naming the scenario when the state is not one dem accepts.
[[nodiscard]] dem::Simulation make_simulation(const PackOptions& o, const io::Scenario& sc,
                                              std::optional<io::Checkpoint>& checkpoint);

}  // namespace mgcd::apps
