#pragma once
// One rank's part of a distributed run (internal): dem::Partition over MPI. It owns the
// rank's view of the decomposition between builds (which local slots it owns, their global
// slots, the ghost plan) and does the builds' migrations (docs/distributed.md "Determinism").

#include <chrono>
#include <string>
#include <vector>

#include "mgcd/dem/partition.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/dist/balance.hpp"
#include "mgcd/dist/brick_grid.hpp"
#include "mgcd/dist/comm.hpp"
#include "mgcd/dist/distributed_simulation.hpp"
#include "mgcd/dist/migrate.hpp"

namespace mgcd::dist {

/// The scalars of a whole state, as rank 0 read them.
struct StateHead {
  std::uint64_t step = 0, builds = 0, detector_pairs = 0, particles = 0;
  dem::PackingBox box;
};
[[nodiscard]] StateHead broadcast_head(const Comm& comm, const dem::SimulationState& whole);

/// Every rank's message joined: the first non-empty one in rank order ("" when all are).
[[nodiscard]] std::string agree(const Comm& comm, const std::string& mine);

class RankPartition final : public dem::Partition {
 public:
  RankPartition(const Comm& comm, const BrickGrid& grid) : comm_(comm), grid_(grid) {}

  [[nodiscard]] const std::vector<std::uint8_t>& owned() const override { return owned_; }
  [[nodiscard]] const std::vector<std::uint64_t>& global_slot() const override { return slot_; }
  void refresh_ghosts(dem::ParticleStore& p, bool radii) override;
  [[nodiscard]] std::array<double, 2> top_two(std::array<double, 2> mine) override;
  [[nodiscard]] std::string rebuild(dem::SimulationState& s, dem::NeighborList& list, double skin,
                                    const dem::SpeedMargins& margins, bool renumber) override;
  [[nodiscard]] dem::RankTally reduce(const dem::RankTally& mine) override;

  /// This rank's local state from the whole state on rank 0: its particles, and the last
  /// build's list over them rebuilt from the build's boxes (reference positions and radii).
  [[nodiscard]] dem::SimulationState distribute(const dem::SimulationState& whole, double skin);
  /// The whole state from every rank's local state `s`, on every rank (to_root: on rank 0
  /// only; the other ranks get an empty state).
  [[nodiscard]] dem::SimulationState gather(const dem::SimulationState& s, bool to_root) const;

  [[nodiscard]] const BrickGrid& grid() const noexcept { return grid_; }
  void set_balance(BalanceOptions o) { balance_ = std::move(o); }

  CommStats stats;

 private:
  /// At a build, before the migration: every rank's seconds of work since the last build, and
  /// the cuts moved by them when the busiest rank is over the threshold (balance.hpp).
  void balance();
  /// Takes the merged view's bookkeeping (owned flags, global slots, places).
  void adopt(const LocalView& v);

  Comm comm_;
  BrickGrid grid_;
  HaloPlan plan_;
  std::vector<std::uint8_t> owned_;
  std::vector<std::uint64_t> slot_;
  std::vector<std::uint32_t> owned_at_, ghost_at_;
  BalanceOptions balance_;
  bool timed_ = false;  ///< An interval since the last build is being timed.
  std::chrono::steady_clock::time_point since_;
  double collectives_since_ = 0.0;
};

}  // namespace mgcd::dist
