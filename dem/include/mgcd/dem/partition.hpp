#pragma once
/// One rank's part of a distributed run, as a Simulation sees it (Simulation::set_partition).
/// mgcd::dist implements it over MPI; dem knows no MPI. A Simulation without a partition runs
/// alone, exactly as before.
///
/// With a partition the Simulation's particles are the rank's owned particles and its ghosts
/// (copies of other ranks' particles within the ghost shell), all in increasing global slot
/// (the slot one process would give them), so that every owned particle sums its pair forces
/// in the one-process order (docs/distributed.md "Determinism"). The Simulation then asks the
/// partition for what needs all ranks: the ghosts' data after each drift, the rebuild test,
/// the neighbour builds (migration, renumbering, ghosts), and the step's figures and guards.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mgcd/dem/detail/int128.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

struct SimulationState;

/// The figures of one step over a rank's owned particles (and the listed pairs whose i-end it
/// owns), made so that the ranks' figures combine exactly into the one-process figures: counts
/// add, maxima are maxima, the kinetic energies are fixed-point sums of 2^-64 J per particle
/// (any split gives the same bits), and the particles named are the lowest global slot.
struct RankTally {
  using Int128 = detail::Int128;
  std::uint64_t particles = 0;     ///< Owned particles.
  std::uint64_t listed_pairs = 0;  ///< Listed pairs with an owned i-end.
  std::uint64_t contacts = 0;
  std::uint64_t wall_contacts = 0;
  double max_overlap = 0.0;
  double max_overlap_ratio = 0.0;
  std::uint64_t worst_slot = ~std::uint64_t{0};  ///< Global slot with the largest ratio.
  std::uint64_t worst_id = 0;
  Int128 kinetic_translational = 0;  ///< 2^-64 J
  Int128 kinetic_rotational = 0;
  std::uint64_t energy_bad = 0;      ///< Particles whose energy did not fit (NaN, > 2^62 J).
  double max_speed2 = 0.0;
  std::uint64_t bad_slot = ~std::uint64_t{0};  ///< Lowest global slot over the speed limit.
  std::uint64_t bad_id = 0;
  double bad_speed = 0.0;       ///< |v| of that particle (m/s)
  double bad_spin_speed = 0.0;  ///< |w| R of that particle (m/s)

  /// b into a (the combination of two ranks' tallies; commutative and exact).
  static RankTally join(RankTally a, const RankTally& b) noexcept;
  [[nodiscard]] double translational_energy() const noexcept;
  [[nodiscard]] double rotational_energy() const noexcept;
};

class Partition {
 public:
  virtual ~Partition() = default;
  /// 1 for the local slots this rank owns, 0 for ghosts.
  [[nodiscard]] virtual const std::vector<std::uint8_t>& owned() const = 0;
  /// The global slot of every local slot (increasing).
  [[nodiscard]] virtual const std::vector<std::uint64_t>& global_slot() const = 0;
  /// After every local particle's first half kick and drift: the ghosts' position, velocity,
  /// angular velocity and, when `radii` (a step that set the radii: the growing stage), radius
  /// from their owners.
  virtual void refresh_ghosts(ParticleStore& p, bool radii) = 0;
  /// The two largest of every rank's two largest d_k (the rebuild test's input).
  [[nodiscard]] virtual std::array<double, 2> top_two(std::array<double, 2> mine) = 0;
  /// A neighbour build: the owned particles move to the owners of their centres (renumbered
  /// first when `renumber`), the ghosts are gathered, and `list` is rebuilt over the new local
  /// particles with the histories carried; s.particles, s.wall_history and s.neighbors are
  /// replaced (s.neighbors.builds goes up by one). Returns an error message, the same on every
  /// rank, or "".
  [[nodiscard]] virtual std::string rebuild(SimulationState& s, NeighborList& list, double skin,
                                            const SpeedMargins& margins, bool renumber) = 0;
  /// Every rank's tally combined (RankTally::join over the ranks).
  [[nodiscard]] virtual RankTally reduce(const RankTally& mine) = 0;
};

}  // namespace mgcd::dem
