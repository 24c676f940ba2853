#pragma once
/// A DEM run over the ranks of a Comm: each rank steps a dem::Simulation over its owned
/// particles and ghosts (dem/include/mgcd/dem/partition.hpp), with its own threads. The state
/// after any number of steps is the one-process state bit for bit (docs/distributed.md
/// "Determinism"); gather() makes the whole state, in one-process slot order, on every rank.
///
/// Every member function is collective (every rank calls it, in the same order), except the
/// accessors of the local part.

#include <memory>
#include <string>

#include "mgcd/dem/simulation.hpp"
#include "mgcd/dist/balance.hpp"
#include "mgcd/dist/brick_grid.hpp"
#include "mgcd/dist/comm.hpp"

namespace mgcd::dist {

class RankPartition;

/// What a rank sent and held, summed since the start (or the last reset).
struct CommStats {
  std::uint64_t steps = 0;
  std::uint64_t ghost_bytes = 0;    ///< Bytes of the per-step ghost updates this rank sent.
  std::uint64_t migrate_bytes = 0;  ///< Bytes of migrations and ghost gathers it sent.
  std::uint64_t ghost_steps = 0;    ///< Sum over steps of the ghosts this rank held.
  std::uint64_t owned_steps = 0;    ///< Sum over steps of the particles it owned.
  std::uint64_t balances = 0;       ///< Builds at which the balancer moved the cuts.
  /// Seconds of this rank's builds by phase (waits for the other ranks included): the pair
  /// histories filed by id, the migration (balancer and renumbering included), the margins'
  /// reference speed and the ghost gather, the merged local store, the list over it, and the
  /// histories applied to the new pairs.
  struct BuildSeconds {
    double file = 0.0, migrate = 0.0, ghosts = 0.0, merge = 0.0, list = 0.0, apply = 0.0;
  } build;
  /// Seconds inside collectives (waits for the other ranks included) by where they were
  /// called: the per-step ghost update, the rebuild test, the step's figures, and the builds.
  struct CollectiveSeconds {
    double ghosts = 0.0, rebuild_test = 0.0, figures = 0.0, builds = 0.0;
  } in_collectives;
};

class DistributedSimulation {
 public:
  /// Starts from `whole` (read on rank 0 only: a started one-process Simulation's state, or a
  /// checkpoint's): the particles go to their owners and every rank rebuilds its part of the
  /// last build's list. dims {0, 0, 0}: auto_dims. Throws std::invalid_argument (on every
  /// rank) when the grid does not match the rank count or the state is not one this engine
  /// can split (ids not unique).
  DistributedSimulation(const Comm& comm, const dem::DemParams& params,
                        const dem::SimulationState& whole, GridDims dims,
                        const dem::SimulationOptions& options = {});
  ~DistributedSimulation();
  DistributedSimulation(const DistributedSimulation&) = delete;
  DistributedSimulation& operator=(const DistributedSimulation&) = delete;

  dem::RunStatus step();
  dem::RunStatus run(std::uint64_t n);
  dem::RunStatus run_to_end();

  /// The whole state (particles in one-process slot order, the pair list over global slots,
  /// histories, wall histories), on every rank.
  [[nodiscard]] dem::SimulationState gather() const;
  /// As gather(), on rank 0 only (the other ranks get an empty state): what a checkpoint
  /// needs, without a copy of the whole state on every rank.
  [[nodiscard]] dem::SimulationState gather_to_root() const;

  [[nodiscard]] const dem::Simulation& local() const noexcept { return *sim_; }
  /// 1 for the local slots (of local().particles()) this rank owns, 0 for its ghosts; and
  /// their global slots (the one-process slots, increasing).
  [[nodiscard]] const std::vector<std::uint8_t>& owned() const noexcept;
  [[nodiscard]] const std::vector<std::uint64_t>& global_slot() const noexcept;
  /// Restarts the local Simulation's stage seconds (dem::Simulation::reset_seconds).
  void reset_seconds() noexcept { sim_->reset_seconds(); }
  /// dem::Simulation::end_settled on this rank: call it on every rank with the same message
  /// (a criterion judged on data every rank has, or rank 0's decision broadcast).
  void end_settled(std::string message) { sim_->end_settled(std::move(message)); }
  [[nodiscard]] const Comm& comm() const noexcept { return comm_; }
  /// The decomposition now (its cuts move when the balancer moves them).
  [[nodiscard]] const BrickGrid& grid() const noexcept;
  /// The load balancer's settings (balance.hpp; on by default). Call on every rank alike.
  void set_balance(const BalanceOptions& o);
  [[nodiscard]] const CommStats& comm_stats() const noexcept;
  [[nodiscard]] std::uint64_t step_count() const noexcept { return sim_->step_count(); }

 private:
  Comm comm_;
  std::unique_ptr<RankPartition> partition_;
  std::unique_ptr<dem::Simulation> sim_;
};

}  // namespace mgcd::dist
