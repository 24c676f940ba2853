#pragma once
// Test scenes shared by the dem, io and apps tests (and the io frame benchmark): the paper's
// growing start for a binary (or monosize) bed, with seeded random initial velocities. Every
// suite that needs "a small bed that moves" builds it here, so the scenes stay one definition.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "mgcd/core/workloads.hpp"
#include "mgcd/dem/initial_state.hpp"

namespace mgcd::testing {

/// Range of each velocity component of a scene (m/s).
struct VelocityRange {
  double lo = -0.5;
  double hi = 0.5;
};

/// Uniform random velocities, one per particle of `s`, drawn from Rng(seed): vx and vy in
/// `xy`, vz in `z` (replaces any velocities `s` had).
inline void add_random_velocities(dem::InitialState& s, std::uint64_t seed, VelocityRange xy,
                                  VelocityRange z) {
  workloads::Rng rng(seed);
  s.velocity.clear();
  s.velocity.reserve(s.position.size());
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    // One draw per statement, so the order is fixed: z, then y, then x.
    const double vz = rng.uniform(z.lo, z.hi);
    const double vy = rng.uniform(xy.lo, xy.hi);
    const double vx = rng.uniform(xy.lo, xy.hi);
    s.velocity.emplace_back(vx, vy, vz);
  }
}

/// The growing protocol's start (make_growing_state, positions from `place_seed`) for n_big
/// spheres of r_big and n_small of r_small (species 0 and 1), with velocities from
/// `velocity_seed` (components in `xy`, `z`).
inline dem::InitialState moving_binary_bed(std::size_t n_big, double r_big, std::size_t n_small,
                                           double r_small, std::uint64_t place_seed,
                                           std::uint64_t velocity_seed, VelocityRange xy = {},
                                           VelocityRange z = {}) {
  dem::InitialState s = dem::make_growing_state(dem::binary_radii(n_big, r_big, n_small, r_small),
                                                place_seed, dem::binary_species(n_big, n_small));
  add_random_velocities(s, velocity_seed, xy, z);
  return s;
}

/// n spheres of radius r (species 0), likewise.
inline dem::InitialState moving_monosize_bed(std::size_t n, double r, std::uint64_t place_seed,
                                             std::uint64_t velocity_seed, VelocityRange v = {}) {
  dem::InitialState s = dem::make_growing_state(std::vector<double>(n, r), place_seed);
  add_random_velocities(s, velocity_seed, v, v);
  return s;
}

}  // namespace mgcd::testing
