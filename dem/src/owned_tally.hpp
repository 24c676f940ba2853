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
#include "mgcd/dem/partition.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem::detail {

/// The step's counts and energies over the owned slots (owned[k] != 0): listed pairs whose
/// i-end is owned and their contacts (touched: the forces stage's flags), wall contacts, kinetic
/// energies, the speed guard; particles named by global slot. limit2 = max_speed^2. (The
/// overlap maxima come from the forces stage.)
RankTally owned_tally(const ParticleStore& p, const NeighborState& nb,
                      const std::vector<std::uint8_t>& touched,
                      const std::vector<std::uint8_t>& owned,
                      const std::vector<std::uint64_t>& global_slot, double limit2);

/// The two largest d_k (kick_drift's rebuild-test distances) over the owned slots.
std::array<double, 2> owned_top_two(const ParticleStore& p, const NeighborState& nb,
                                    const std::vector<std::uint8_t>& owned);

}  // namespace mgcd::dem::detail
