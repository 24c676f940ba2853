#pragma once
// The figures of a rank's owned particles after a step, and their rebuild-test distances
// (internal): separate passes over the owned slots, so that the one-process stages stay as they
// are. Each value is made with the same operations as the stage that makes it in one process
// (the wall's z < r, close_kick's v . v, kick_drift's distances), so the ranks' tallies
// combine into the one-process figures (partition.hpp, RankTally).

#include <array>
#include <cstdint>
#include <vector>

#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"
#include "mgcd/dem/partition.hpp"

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
