#pragma once
// summary.json: what a run measured and how it ended, written atomically at the end of a run
// (also after a blow-up or a signal, so the folder always says how its run stopped).
//
// Keys: version, scenario, scenario_hash, state_hash, end ("step limit" | "settled" | "error" |
// "interrupted"), end_message, exit_code, particles, steps, total_steps, growing_steps,
// simulated_time, resumed_from_step (null for a fresh run), threads, wall_seconds,
// run_wall_seconds (the run's processes together: wall_seconds plus the earlier summary's
// run_wall_seconds when this process resumed the checkpoint that summary ended with; a process
// killed without writing its summary is not counted, so it is then a lower bound),
// steps_per_second, particle_steps_per_second (both over this process's steps), peak_rss_bytes
// and peak_rss_bytes_per_particle (the process's peak resident memory, getrusage), stage_seconds
// {detect, forces, gather, integrate, output, other}, packing_density {value, top, plane,
// below_top, highest_top, airborne} (Eq. 17 under the bed's top: dem/bed_density.hpp), profile {dz,
// z_lo[], phi[]} (phi(z) in bins from the wall to the highest particle top), kinetic_energy (=
// _translational + _rotational), contacts, wall_contacts, max_overlap, max_overlap_ratio,
// neighbor_builds, frames, checkpoint {file, step} (null if none), warnings[], ranks (1 for one
// process), decomposition (null for one process; a run over MPI ranks: grid [P, Q, R],
// ghost_fraction (ghosts held per particle owned, over ranks and steps), ghost_bytes_per_step and
// migrate_bytes_per_step (sent between ranks, all ranks, averaged over this process's steps),
// peak_rss_bytes_all_ranks, wait_seconds {ghost_update, rebuild_test, figures, builds}: each a
// list of every rank's seconds inside those collectives, in rank order, which is mostly waiting
// for slower ranks). In a run over ranks the figures are those of all ranks (the whole
// bed); wall_seconds, stage_seconds, threads and peak_rss_bytes are rank 0's.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mgcd/dem/bed_density.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/scenario.hpp"

namespace mgcd::apps {

/// What a run over MPI ranks reports about its decomposition (summary.json "decomposition").
struct RanksRecord {
  int ranks = 1;
  std::array<int, 3> grid{1, 1, 1};
  double ghost_fraction = 0.0;
  double ghost_bytes_per_step = 0.0;
  double migrate_bytes_per_step = 0.0;
  std::optional<std::uint64_t> peak_rss_bytes_all_ranks;
  std::uint64_t balances = 0;               ///< Builds at which the load balancer moved cuts.
  std::array<std::vector<double>, 3> cuts;  ///< The bricks' boundaries per axis at the end.
  /// Per rank (rank order): seconds inside the ghost update, the rebuild test, the figures'
  /// reduction and the builds' collectives.
  std::vector<std::array<double, 4>> wait_seconds;
};

struct RunRecord {
  std::string end;  ///< run_end_name, "interrupted" (a signal) or "until" (--until).
  std::string end_message;
  int exit_code = 0;
  std::optional<std::uint64_t> resumed_from;
  int threads = 1;
  double wall_seconds = 0.0;          ///< This process's step loop, output included.
  double earlier_wall_seconds = 0.0;  ///< The processes this one continues (run_wall_seconds).
  std::uint64_t steps_run = 0;        ///< Steps this process made.
  double output_seconds = 0.0;  ///< Frame snapshots, checkpoints, levels (step loop's thread).
  dem::StageSeconds stages;
  std::size_t frames = 0;
  std::optional<std::uint64_t> checkpoint_step;
  std::string checkpoint_file;
  std::vector<std::string> warnings;
  std::optional<RanksRecord> ranks;  ///< A run over MPI ranks.
};

/// This process's peak resident set so far (getrusage), in bytes; nullopt when the system does
/// not say.
[[nodiscard]] std::optional<std::uint64_t> peak_rss_bytes();

/// The φ(z) bin height the summary uses: measure.profile_dz, else the largest target radius.
[[nodiscard]] double profile_bin(const dem::ParticleStore& p, const io::Scenario& sc);

/// `sim`: the run's figures (status, step, last step); `whole`: the whole state (one process:
/// sim.state(); a run over ranks: gathered) and `bed` its Eq. 17 density.
[[nodiscard]] std::string summary_json(const dem::Simulation& sim,
                                       const dem::SimulationState& whole,
                                       const dem::BedDensity& bed, const io::Scenario& sc,
                                       const RunRecord& run);
/// The run_wall_seconds of the summary `file` when it ended at `resume_step` (the run this one
/// continues), else 0: no summary, not ours, or from another state.
[[nodiscard]] double earlier_wall_seconds(const std::filesystem::path& file,
                                          std::uint64_t resume_step);
/// Atomic write (temporary file + rename), replacing an earlier summary.
void write_summary(const std::filesystem::path& file, const std::string& json);

}  // namespace mgcd::apps
