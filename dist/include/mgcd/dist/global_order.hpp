#pragma once
/// The distributed particle renumbering: the global slots the one-process run gives the same
/// particles (dem's Morton renumbering, dem/include/mgcd/dem/morton.hpp), computed from every
/// rank's owned particles. A rank that keeps its particles, owned and ghosts, in increasing
/// global slot sums each particle's pair forces in the one-process order (docs/distributed.md
/// "Determinism").
///
/// The key is dem's split Morton key (morton_split.hpp); its frame comes from a global min and
/// max of z and the sum of every rank's cost weights (global_frame); the keys of all particles are gathered on every
/// rank (8 bytes per particle: the key beside the old slot) and sorted, so the order is the
/// one-process run's stable sort by key. That gather is O(N) per rank: a sample sort would
/// make it O(N / ranks) (not done yet).

#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/core/pair.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/morton_split.hpp"
#include "mgcd/dem/particle_store.hpp"
#include "mgcd/dist/comm.hpp"

namespace mgcd::dist {

/// The renumbering's frame from every rank's local state (p: owned particles and ghosts; pairs:
/// the rank's list over them; global_slot, owned: per local particle): the one-process frame
/// (dem::detail::reorder_particles) of the whole state, on every rank.
[[nodiscard]] dem::MortonFrame global_frame(const Comm& comm, const dem::ParticleStore& p,
                                            const dem::PackingBox& box, std::span<const Pair> pairs,
                                            std::span<const std::uint64_t> global_slot,
                                            std::span<const std::uint8_t> owned);

/// position[k], old_slot[k]: an owned particle (global slots < 2^32, unique over the ranks).
/// new_slot[k]: its slot after the renumbering. Fewer than 2 particles in all: unchanged (as
/// one process does).
void global_renumber(const Comm& comm, const dem::PackingBox& box, const dem::MortonFrame& frame,
                     std::span<const dem::Vec3d> position, std::span<const std::uint64_t> old_slot,
                     std::vector<std::uint64_t>& new_slot);

}  // namespace mgcd::dist
