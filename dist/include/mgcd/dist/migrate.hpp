#pragma once
/// Moving particles between ranks at a neighbour build, and refreshing the ghosts every step.
///
/// At a build: migrate() sends every owned particle to the owner of its centre (with its wall
/// history and filed pair histories); gather_ghosts() sends every owned particle (without its
/// histories: pack_ghost) to each rank whose brick lies within its shell width
/// (BrickGrid::ghost_ranks) and returns the ghosts, sorted by global slot, with the plan that
/// later steps reuse: between builds the ghost set stays the same and update_ghosts() sends
/// only what the pair forces read (position, velocity, angular velocity, radius), bit for bit,
/// and after prune_halo() only to the ghosts the rank's pairs read.

#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/dist/brick_grid.hpp"
#include "mgcd/dist/bundle.hpp"
#include "mgcd/dist/comm.hpp"
#include "mgcd/dist/ghost_rule.hpp"

namespace mgcd::dist {

/// Every particle of `mine` goes to grid.owner() of its centre; returns this rank's particles,
/// sorted by global slot. bytes_sent (optional) adds the bytes this rank sent to others.
[[nodiscard]] Bundle migrate(const Comm& comm, const BrickGrid& grid, const Bundle& mine,
                             std::uint64_t* bytes_sent = nullptr);
/// migrate() of the particles ks of `from` (the others, a rank's ghosts, stay behind).
[[nodiscard]] Bundle migrate(const Comm& comm, const BrickGrid& grid, const Bundle& from,
                             std::span<const std::uint32_t> ks, std::uint64_t* bytes_sent = nullptr);

/// The ghost traffic of one build: which owned particles go to which rank, and where the
/// received ones sit among the ghosts.
struct HaloPlan {
  std::vector<std::vector<std::uint32_t>> send;  ///< Per rank: indices into the owned bundle.
  /// Ghost updated[q] is the received_at[q]-th record received (in rank order).
  std::vector<std::uint32_t> received_at;
  /// Ghosts received from each rank (the updates' sizes are known from it).
  std::vector<std::size_t> from_count;
  /// The ghosts (sorted order) the updates write, ascending: all of them after gather_ghosts,
  /// the ones a listed pair reads after prune_halo. received_at is indexed like it.
  std::vector<std::uint32_t> updated;
  [[nodiscard]] std::uint64_t ghosts_sent() const noexcept;
  /// update_ghosts' buffers, kept between steps (no allocation per step).
  Bytes send_buffer, receive_buffer;
};

/// The ghosts of this rank (sorted by global slot), and the plan: owned particle k goes to
/// every other rank whose brick lies within widths[k] of its centre (BrickGrid::ghost_ranks).
/// widths: one per owned particle. Throws std::invalid_argument on a size mismatch.
[[nodiscard]] Bundle gather_ghosts(const Comm& comm, const BrickGrid& grid, const Bundle& owned,
                                   std::span<const double> widths, HaloPlan& plan,
                                   std::uint64_t* bytes_sent = nullptr);
/// The ghosts of this rank (sorted by global slot), and the plan: owned particle k goes to the
/// ranks targets.ranks[targets.start[k] .. targets.start[k + 1]) (ghost_rule.hpp). Throws
/// std::invalid_argument when the targets do not cover the owned particles.
[[nodiscard]] Bundle gather_ghosts(const Comm& comm, const Bundle& owned,
                                   const GhostTargets& targets, HaloPlan& plan,
                                   std::uint64_t* bytes_sent = nullptr);
/// gather_ghosts() with one shell width w for every particle.
[[nodiscard]] Bundle gather_ghosts(const Comm& comm, const BrickGrid& grid, const Bundle& owned,
                                   double w, HaloPlan& plan, std::uint64_t* bytes_sent = nullptr);

/// The fields update_ghosts() moves, per particle: position, velocity, omega (3 doubles each)
/// and, while the radii grow, the radius.
[[nodiscard]] constexpr std::size_t halo_bytes(bool radius) noexcept {
  return (radius ? 10 : 9) * sizeof(double);
}

/// Sends the owned particles' position, velocity, omega and (when `radius`: a step that
/// changed the radii) radius along `plan` and writes them into the ghosts: owned[i] is owned
/// particle i's place in `local`, ghost[g] ghost g's. Every rank passes the same `radius`.
/// Returns the bytes this rank sent.
std::uint64_t update_ghosts(const Comm& comm, HaloPlan& plan,
                            const std::vector<std::uint32_t>& owned,
                            const std::vector<std::uint32_t>& ghost, dem::ParticleStore& local,
                            bool radius);

/// After the list over the local particles is built: the per-step updates go only to the
/// ghosts a listed pair reads (used[g] != 0 for ghost g, sorted order; on B late about half of
/// them). The others keep the build's data, which nothing reads before the next build. Each
/// rank tells the owners which of their records it reads, a bit per record (one collective of
/// known sizes). Throws std::invalid_argument when `used` (a flag per ghost) is too short.
void prune_halo(const Comm& comm, HaloPlan& plan, std::span<const std::uint8_t> used);

/// The owned and ghost particles merged in increasing global slot: the local bundle, with
/// owned_at[i] / ghost_at[g] the places of owned particle i and ghost g, and is_owned per place.
struct LocalView {
  Bundle local;
  std::vector<std::uint32_t> owned_at, ghost_at;
  std::vector<std::uint8_t> is_owned;
};
[[nodiscard]] LocalView merge_local(const Bundle& owned, const Bundle& ghosts);

}  // namespace mgcd::dist
