#pragma once
// Particle order along a space-filling curve (internal). Slots are renumbered so that
// neighbours in space are neighbours in memory: the pair list (sorted by slot) then walks the
// particle arrays nearly in order, which matters once they outgrow the caches (a random initial
// order, as the growing protocol and random sequential addition give, costs several cache
// misses per pair). Ids stay with their particles; pairs, histories and wall histories follow
// the renumbering, so a run goes on exactly as the physics says (not bitwise as without it:
// the order of summation changes).

#include <cstdint>
#include <vector>

#include "mgcd/core/radix_sort.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem::detail {

struct ReorderScratch {
  std::vector<std::uint32_t> order, order_tmp, inverse, pair_order, pair_order_tmp;
  std::vector<std::uint64_t> key, weight;
  RadixScratch radix;
};

/// Sorts the particles along the split Morton curve of their positions (morton_split.hpp: x, y
/// taken periodically, z between the lowest and highest centre, cut first where the estimated
/// work is halved), then renumbers the listed pairs (i < j again, the
/// image shift and the history negated where i and j swap), sorts them by (i, j), and permutes
/// the wall histories and the list's reference positions alongside. The pairs and histories
/// are permuted through `spare` (NeighborList::spare_pair_buffers: no third copy of the list is
/// kept for this); on return `spare` holds the old order's arrays.
void reorder_particles(ParticleStore& p, NeighborState& nb, std::vector<Vec3d>& wall_history,
                       const PackingBox& box, ReorderScratch& s, PairBuffers spare);

}  // namespace mgcd::dem::detail
