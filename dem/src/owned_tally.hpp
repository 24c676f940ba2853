#pragma once
// The figures of a rank's owned particles after a step, and their rebuild-test distances
// (internal). A step makes the particles' share in the finish's closing kick (OwnedSums, through
// FinishArgs::global_slot) and the pair counts from the ghost pairs; the passes here are their
// twins. Each value is made with the same operations as the stage that makes it in one process
// (the wall's z < r, close_kick's v . v, kick_drift's distances), so the ranks' tallies
// combine into the one-process figures (partition.hpp, RankTally).

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"
#include "mgcd/dem/partition.hpp"
#include "mgcd/dem/detail/v3.hpp"
#include "fixed_point.hpp"

namespace mgcd::dem::detail {

/// The listed pairs whose i-end this rank does not own (a ghost's), made once per build: with
/// them a step counts the owned pairs' contacts as all contacts less the ghosts' (a pass over
/// the few ghost pairs, not over the list).
struct GhostPairs {
  std::vector<std::uint32_t> pairs;          ///< Their indices in the list, ascending.
  std::uint64_t owned_listed = 0;            ///< The listed pairs whose i-end is owned.
  std::uint64_t builds = ~std::uint64_t{0};  ///< The list build they belong to.
  std::size_t listed = 0;                    ///< The list's size then.
  [[nodiscard]] bool belong_to(const NeighborState& nb) const noexcept {
    return builds == nb.builds && listed == nb.pairs.size();
  }
};
[[nodiscard]] GhostPairs ghost_pairs(const NeighborState& nb,
                                     const std::vector<std::uint8_t>& owned);

/// An owned particle's share of a RankTally after the closing kick (its wall contact, kinetic
/// energies as fixed-point 2^-64 J, the speed guard), summed in locals over a run of slots:
/// the one definition, used by the finish of a partitioned step (forces.cpp) and by
/// owned_particle_tally, its twin pass.
struct OwnedSums {
  static constexpr double kScale = 0x1p64, kLimit = 0x1p62;
  std::uint64_t particles = 0, wall = 0, energy_bad = 0;
  RankTally::Int128 kt = 0, kr = 0;
  double max_v2 = 0.0;
  std::size_t bad = ~std::size_t{0};  ///< The first slot over the limit (slots ascend).

  /// Slot k's share from its state: add_kicked with the values read from p.
  [[gnu::always_inline]] void add(const ParticleStore& p, std::size_t k, double limit2) noexcept {
    const V3 v = load(p.velocity[k]), w = load(p.omega[k]);
    add_kicked(k, p.position[k].z() < p.radius[k], dot(v, v), dot(w, w), p.mass[k],
               p.inertia[k], p.target_radius[k], limit2);
  }
  /// Slot k's share from what the closing kick has in hand: its wall test (z < R), v . v and
  /// w . w of the new velocities, mass, moment of inertia and target radius.
  [[gnu::always_inline]] void add_kicked(std::size_t k, bool on_wall, double v2, double w2,
                                         double mass, double inertia, double rt,
                                         double limit2) noexcept {
    ++particles;
    wall += on_wall ? 1 : 0;
    const double et = 0.5 * mass * v2, er = 0.5 * inertia * w2;
    if (std::fabs(et) < kLimit && std::fabs(er) < kLimit) {
      kt += to_int128(et * kScale);
      kr += to_int128(er * kScale);
    } else {
      ++energy_bad;
    }
    if (v2 > max_v2) max_v2 = v2;
    if ((!(v2 <= limit2) || !(w2 * rt * rt <= limit2)) && bad == ~std::size_t{0}) bad = k;
  }
  /// These sums into t (the bad particle named by its global slot when it is t's lowest).
  void into(RankTally& t, const ParticleStore& p, const std::uint64_t* global_slot) const noexcept {
    t.particles += particles;
    t.wall_contacts += wall;
    t.energy_bad += energy_bad;
    t.kinetic_translational += kt;
    t.kinetic_rotational += kr;
    t.max_speed2 = std::max(t.max_speed2, max_v2);
    if (bad != ~std::size_t{0} && global_slot[bad] < t.bad_slot) {
      const double rt = p.target_radius[bad];
      t.bad_slot = global_slot[bad];
      t.bad_id = p.id[bad];
      t.bad_speed = p.velocity[bad].norm();
      t.bad_spin_speed = p.omega[bad].norm() * rt;
    }
  }
};

/// The owned particles' part of owned_tally by a pass of its own (the twin of the partitioned
/// finish's, which a step uses): particles, wall contacts, kinetic energies, the speed guard.
RankTally owned_particle_tally(const ParticleStore& p, const std::vector<std::uint8_t>& owned,
                               const std::vector<std::uint64_t>& global_slot, double limit2);

/// The pair counts of owned_tally alone: listed pairs whose i-end is owned, and their
/// contacts (all_contacts less the ghost pairs' touched).
RankTally owned_pair_tally(const GhostPairs& ghost, const std::vector<std::uint8_t>& touched,
                           std::uint64_t all_contacts);


/// The step's counts and energies over the owned slots (owned[k] != 0): listed pairs whose
/// i-end is owned and their contacts (all_contacts: the forces stage's count over every listed
/// pair; touched: its flags; ghost: ghost_pairs of this list), wall contacts, kinetic energies,
/// the speed guard; particles named by global slot. limit2 = max_speed^2. (The overlap maxima
/// come from the forces stage.)
RankTally owned_tally(const ParticleStore& p, const GhostPairs& ghost,
                      const std::vector<std::uint8_t>& touched, std::uint64_t all_contacts,
                      const std::vector<std::uint8_t>& owned,
                      const std::vector<std::uint64_t>& global_slot, double limit2);

/// owned_tally's pair counts by a pass over every listed pair (its brute-force twin): listed
/// pairs whose i-end is owned, and those of them touched.
[[nodiscard]] std::array<std::uint64_t, 2> owned_pair_counts_brute(
    const NeighborState& nb, const std::vector<std::uint8_t>& touched,
    const std::vector<std::uint8_t>& owned);

/// The two largest d_k (kick_drift's rebuild-test distances) over the owned slots, by a pass of
/// their own: the brute-force twin of kick_drift's `owned` mask (which a step uses).
std::array<double, 2> owned_top_two(const ParticleStore& p, const NeighborState& nb,
                                    const std::vector<std::uint8_t>& owned);

}  // namespace mgcd::dem::detail
