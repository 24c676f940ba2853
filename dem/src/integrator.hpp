#pragma once
// Velocity Verlet, split around the force evaluation (internal):
//   kick_drift: v += dt/2 F/m, w += dt/2 T/I, x += dt v (and the growing stage's radius ramp);
//   [forces at the new positions, with the half-step velocities]
//   kick:       v += dt/2 F/m, w += dt/2 T/I, plus the energies and the speed guard.
// Rotation only enters through w (spheres: orientation is not needed). Parallel per particle,
// bitwise the same for any thread count.

#include <cstdint>

#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem::detail {

/// `grow_fraction` < 0 leaves the radii alone; otherwise radius = fraction * target_radius.
void kick_drift(ParticleStore& p, double dt, double grow_fraction);

struct KickTally {
  double kinetic_translational = 0.0;  ///< (J)
  double kinetic_rotational = 0.0;     ///< (J)
  double max_speed2 = 0.0;             ///< (m^2/s^2)
  /// First particle (lowest slot) whose speed or spin surface speed is above the limit or not
  /// a number; all ones if none.
  std::uint64_t first_bad = ~std::uint64_t{0};
};

KickTally kick(ParticleStore& p, double dt, double max_speed);

}  // namespace mgcd::dem::detail
