#pragma once
/// What a packing is measured by (paper Eq. 17 and the usual granular observables). Free
/// functions of the particle arrays; exact geometry (spherical caps), no sampling. Parallel
/// through mgcd::par and bitwise the same for any thread count.

#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/core/pair.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

/// Volume (m^3) of the ball of centre height zc and radius r between the planes z = a and
/// z = b (a <= b): pi [r^2 u - u^3 / 3] over u = z - zc clamped to [-r, r].
[[nodiscard]] double sphere_slab_volume(double zc, double r, double a, double b) noexcept;

/// Volume fraction of the slab z in [z_lo, z_hi] over the box's full periodic cross-section:
/// sum of sphere-slab volumes / (lx ly (z_hi - z_lo)). Uses the current radii.
[[nodiscard]] double slab_density(const ParticleStore& p, const PackingBox& box, double z_lo,
                                  double z_hi);

struct PackingDensity {
  double density = 0.0;  ///< Eq. 17.
  double top = 0.0;      ///< Highest particle top max(z + R) (m).
  double plane = 0.0;    ///< Upper face of the calculation cuboid, top - below_top (m).
};

/// Paper Eq. 17: the calculation cuboid spans the full periodic cross-section from the wall
/// z = 0 to a plane `below_top` (m; 0.3 in the paper) under the highest particle top. Density 0
/// with plane <= 0 when the bed is not that high.
[[nodiscard]] PackingDensity packing_density(const ParticleStore& p, const PackingBox& box,
                                             double below_top);

/// phi(z) in bins [k dz, (k+1) dz), k = 0 .. bins-1, with exact sphere-slab volumes.
[[nodiscard]] std::vector<double> density_profile(const ParticleStore& p, const PackingBox& box,
                                                  double dz, std::size_t bins);

struct Energies {
  double translational = 0.0;  ///< sum 1/2 m v^2 (J)
  double rotational = 0.0;     ///< sum 1/2 I w^2 (J)
  double potential = 0.0;      ///< sum m g z (J), for the given g
  [[nodiscard]] double kinetic() const noexcept { return translational + rotational; }
};
[[nodiscard]] Energies energies(const ParticleStore& p, double gravity);

/// Contacts by geometry (current positions and radii): pairs of the list that overlap, and
/// particles that overlap the wall z = 0.
struct ContactStats {
  std::uint64_t pair_contacts = 0;
  std::uint64_t wall_contacts = 0;
  double max_overlap = 0.0;   ///< (m), pairs and wall
  double mean_overlap = 0.0;  ///< (m), over pair and wall contacts
  /// Mean contacts per particle, 2 pair_contacts / n (wall contacts not counted).
  double coordination = 0.0;
};
[[nodiscard]] ContactStats contact_stats(const ParticleStore& p, const PackingBox& box,
                                         std::span<const Pair> pairs);

/// Per-particle contact count (pair contacts, plus 1 for the wall when include_wall).
[[nodiscard]] std::vector<std::uint32_t> coordination_numbers(const ParticleStore& p,
                                                              const PackingBox& box,
                                                              std::span<const Pair> pairs,
                                                              bool include_wall);

/// Branch vector x_i - (x_j + shift L) of a listed pair.
[[nodiscard]] inline Vec3d branch(const ParticleStore& p, const PackingBox& box, const Pair& pr) {
  return p.position[pr.i] - p.position[pr.j] -
         Vec3d(pr.shift[0] * box.lx, pr.shift[1] * box.ly, 0.0);
}

}  // namespace mgcd::dem
