#pragma once
/// The renumbering's curve with its first cut where the work is halved (docs/scaling.md, "The
/// forces stage over owned pieces"). The plain Morton key (morton.hpp) first splits z at the middle of the
/// centres' range; the forces stage then cuts the slots where the estimated work is halved,
/// which in a bed (dense at the bottom, loose at the top) lies well inside the lower half, on a
/// staircase of the curve's smaller blocks: two or three times the cross pairs of a plane. Here
/// the first split is the z cell where the estimated work below comes nearest half the total,
/// and each of the two parts gets a Morton curve of its own over its own z range; two pieces
/// then meet on (nearly) a plane.
///
/// The estimate: per particle kParticleWeight, per listed pair 1 plus kTouchingWeight if its ends
/// touch, counted at the pair's lower-slot end. It weighs a particle more than the cut's own
/// first estimate does (pieces.cpp), because it must guess where the cut ends up once the
/// pieces' measured times have moved it (on M late and the default scenario's bed, toward equal
/// particle counts), and the clock, which depends on the thread count, cannot be used here.
/// It is a function of the state alone (positions, radii, the list), so the order does not
/// depend on the thread count, and the distributed renumbering (mgcd::dist) gives the same
/// weights from its ranks' pieces of the list, summed.

#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/core/pair.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/morton.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

/// The split's cost estimate, per particle and per touching pair (a listed pair counts 1).
inline constexpr std::uint64_t kParticleWeight = 4;
inline constexpr std::uint64_t kTouchingWeight = 1;

/// Cells of z the split is chosen among (those of the Morton key).
inline constexpr std::uint32_t kZCells = 1u << kMortonBits;

/// The key's frame: z over [z_lo, z_lo + z_extent] in kZCells cells; cells below `split` form
/// the lower part, the others the upper part.
struct MortonFrame {
  double z_lo = 0.0;
  double z_extent = 1.0;
  std::uint32_t split = kZCells / 2;
};

/// The z cell of a centre in the frame (morton_cell's rules: clamped, NaN to 0).
[[nodiscard]] inline std::uint64_t z_cell(double z, const MortonFrame& f) noexcept {
  return detail::morton_cell(z, f.z_lo, f.z_extent);
}

/// The key: the part (lower 0, upper 1) above a Morton key of x, y (periodic over the box) and
/// z over the part's own range. 3 kMortonBits + 1 bits.
[[nodiscard]] inline std::uint64_t split_morton_key(const Vec3d& x, const PackingBox& box,
                                                    const MortonFrame& f) noexcept {
  const bool upper = z_cell(x.z(), f) >= f.split;
  const double below = f.z_extent * static_cast<double>(f.split) / static_cast<double>(kZCells);
  const double lo = upper ? f.z_lo + below : f.z_lo;
  const double extent = upper ? f.z_extent - below : below;
  return (std::uint64_t{upper} << (3 * kMortonBits)) | morton_key(x, box, lo, extent);
}

/// The split cell of a weight histogram (kZCells entries): the cell c in [1, kZCells - 1] for
/// which the weight of the cells below c comes nearest half the total (the lowest such c).
[[nodiscard]] std::uint32_t balanced_split(std::span<const std::uint64_t> weight);

/// Adds the cost estimate of the particles to `weight` (kZCells entries, per z cell of f):
/// kParticleWeight per particle, and 1 (+ kTouchingWeight when the ends touch) per listed pair
/// at its lower end. With global_slot (per particle) and owned (per particle, 1 = counted) --
/// a rank's piece of a distributed state -- the lower end is the one with the smaller global
/// slot, and only owned particles and pairs whose lower end is owned count; else (empty, null)
/// every particle counts and the lower end is the pair's i. The pairs run in parallel.
void add_split_weights(const ParticleStore& p, const PackingBox& box, std::span<const Pair> pairs,
                       const MortonFrame& f, std::span<const std::uint64_t> global_slot,
                       const std::uint8_t* owned, std::vector<std::uint64_t>& weight);

}  // namespace mgcd::dem
