#pragma once
/// Particles as they travel between ranks: every per-particle array of the state (dem's
/// ParticleStore, the wall history), the particle's global slot, and the tangential histories
/// of its contacts keyed by the partner's id. Records are packed to bytes field by field, so a
/// particle arrives bit for bit as it left.
///
/// Pair histories travel with particles: at a neighbour build, each rank files the history of
/// every listed pair with an end it owns under that end (oriented from it to its partner:
/// dem's history of pair (i, j) is i's relative to j, and swapping the ends negates it, as the
/// renumbering does). A rank that then holds both ends of a new pair finds the history under
/// either end, so a contact keeps its spring wherever its particles move.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"
#include "mgcd/dist/comm.hpp"

namespace mgcd::dist {

struct Bundle {
  dem::ParticleStore particles;
  std::vector<dem::Vec3d> wall_history;
  std::vector<std::uint64_t> global_slot;
  /// The neighbour list's reference position and listed radius of the last build (they let a
  /// rank rebuild the last build's list over its particles: a start or a resume).
  std::vector<dem::Vec3d> ref_position;
  std::vector<double> ref_radius;
  /// Particle k's filed histories: entries [history_start[k], history_start[k + 1]) of
  /// history_partner (the partner's id, ascending) and history (k's spring relative to it).
  std::vector<std::uint32_t> history_start{0};
  std::vector<std::uint64_t> history_partner;
  std::vector<dem::Vec3d> history;

  [[nodiscard]] std::size_t size() const noexcept { return global_slot.size(); }
  /// The filed history of `partner` under particle k, or nullptr.
  [[nodiscard]] const dem::Vec3d* find_history(std::size_t k, std::uint64_t partner) const;
};

/// Calls f(b.array...) for every per-particle array of the bundles (the same array of each, in
/// one fixed order: dem's ParticleStore's, the wall history, the global slot, the reference
/// position and radius; not the filed histories). The one list of a particle's fields: every
/// copy, record and merge of particles walks it, so a field added here travels everywhere.
template <class F, class... B>
void for_each_array(F&& f, B&... b) {
  f(b.global_slot...);
  f(b.particles.id...);
  f(b.particles.species...);
  f(b.particles.position...);
  f(b.particles.velocity...);
  f(b.particles.omega...);
  f(b.particles.force...);
  f(b.particles.torque...);
  f(b.wall_history...);
  f(b.ref_position...);
  f(b.particles.radius...);
  f(b.particles.inv_mass...);
  f(b.particles.inv_inertia...);
  f(b.particles.target_radius...);
  f(b.particles.mass...);
  f(b.particles.inertia...);
  f(b.ref_radius...);
}

/// Appends particle k of `from` to `to` (with its histories).
void append(Bundle& to, const Bundle& from, std::size_t k);
/// Appends particles ks[0], ks[1], ... of `from` to `to`, each array gathered at once.
void append(Bundle& to, const Bundle& from, std::span<const std::uint32_t> ks);
/// Appends particle k's record to `out`.
void pack(const Bundle& b, std::size_t k, Bytes& out);
/// Appends particle k's record without its filed histories (a ghost's: every pair a rank lists
/// has an end it owns, and the histories of the last build's pairs are filed under each owned
/// end, so the owned end holds them).
void pack_ghost(const Bundle& b, std::size_t k, Bytes& out);
/// Appends every record in `bytes` to `out`. Throws std::runtime_error on a truncated record.
void unpack(std::span<const std::byte> bytes, Bundle& out);
/// The permutation that sorts b by global slot (order[new] = old), and b sorted by it.
[[nodiscard]] std::vector<std::uint32_t> sort_by_slot(Bundle& b);

/// Files the histories of `list` (pairs over the slots of b) under their owned ends
/// (owned[k] != 0), replacing b's filed histories. Histories that are all-zero bits are the
/// default of a new pair and are not filed.
void file_histories(Bundle& b, const dem::NeighborState& list, std::span<const std::uint8_t> owned);
/// For each pair of `list` (over the slots of b), the history filed under either end (negated
/// when found under j), else zero: list.history is rewritten to match list.pairs.
void apply_histories(const Bundle& b, dem::NeighborState& list);
/// apply_histories() with the particles' ids given apart (b's own ids moved elsewhere).
void apply_histories(const Bundle& b, std::span<const std::uint64_t> id, dem::NeighborState& list);

}  // namespace mgcd::dist
