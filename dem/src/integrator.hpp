#pragma once
// Velocity Verlet, split around the force evaluation (internal):
//   kick_drift:  v += dt/2 F/m, w += dt/2 T/I, x += dt v (and the growing stage's radius ramp),
//                with the neighbour list's rebuild test on the fly;
//   [forces at the new positions, with the half-step velocities]
//   close_kick:  v += dt/2 F/m, w += dt/2 T/I, energies and the speed guard, per particle,
//                called by the gather right after it has summed that particle's force (one
//                pass over the particles instead of two).
// Rotation only enters through w (spheres: orientation is not needed). Parallel per particle,
// bitwise the same for any thread count.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "fixed_point.hpp"
#include "mgcd/dem/detail/top_two.hpp"
#include "mgcd/dem/detail/v3.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem::detail {

struct CutHalo;

/// kick_drift's rebuild-test distance of particle k at x (reference position ref_x, radius r,
/// reference radius ref_r): |u|^2 into `squared` while the radius is the build's (sqrt is
/// monotone: only the winners need one), |u| + growth into `linear` otherwise. One definition
/// for kick_drift and a distributed run's owned particles (owned_tally.cpp).
[[gnu::always_inline]] inline void add_distance(const V3& x, const V3& ref_x, double r,
                                                double ref_r, TopTwo& squared,
                                                TopTwo& linear) noexcept {
  const double growth = r - ref_r;
  const V3 u = x - ref_x;
  const double u2 = dot(u, u);
  if (growth == 0.0)
    squared.add(u2);
  else
    linear.add(std::sqrt(u2) + growth);
}

/// First half step. `grow_fraction` < 0 leaves the radii alone; otherwise radius =
/// fraction * target_radius. Returns the two largest d_k = |x_k - x_k(build)| + (R_k -
/// R_k(build)) (displacement plus radius growth since the last neighbour build), for
/// list_expired. owned (optional): only the slots k with owned[k] != 0 move and count (a rank's
/// own particles; its ghosts are left as they are, their owners' data replaces them).
TopTwo kick_drift(ParticleStore& p, double dt, double grow_fraction, const NeighborState& nb,
                  const std::uint8_t* owned = nullptr);
/// As kick_drift, over the given pieces of the slots (first: P + 1 boundaries, 0 .. n), piece m
/// on the thread that runs piece m of the forces stage (par::for_pieces). halo (optional): each
/// piece then writes its records of the cut's halo for this step (halo.hpp), which is then
/// current.
TopTwo kick_drift(ParticleStore& p, double dt, double grow_fraction, const NeighborState& nb,
                  const std::vector<std::uint32_t>& first, const std::uint8_t* owned = nullptr,
                  CutHalo* halo = nullptr);

/// Whether the neighbour list must be rebuilt, given the two largest d_k of kick_drift.
[[nodiscard]] inline bool list_expired(const TopTwo& d, double skin, RebuildTest test) noexcept {
  return test == RebuildTest::kHalfSkin ? d.first > 0.5 * skin : d.first + d.second > skin;
}

/// An exact sum of doubles, so that any split into pieces joined in any order gives the same
/// bits: each piece's (a leaf's) double sum, made in a fixed order, is added as a fixed-point
/// integer of 2^-64 J (a 128-bit word: sums up to 2^63 J). A value that does not fit (a blow-up:
/// inf, NaN, or beyond 2^62 J per leaf) makes the total NaN.
struct ExactSum {
  Int128 fixed = 0;
  bool bad = false;

  void add(double leaf_sum) noexcept {
    constexpr double kScale = 0x1p64, kLimit = 0x1p62;
    if (!(std::fabs(leaf_sum) < kLimit)) {
      bad = true;
      return;
    }
    fixed += to_int128(leaf_sum * kScale);
  }
  static ExactSum join(ExactSum a, const ExactSum& b) noexcept {
    a.fixed += b.fixed;
    a.bad = a.bad || b.bad;
    return a;
  }
  [[nodiscard]] double value() const noexcept {
    return bad ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(fixed) * 0x1p-64;
  }
};

/// What the closing kicks saw. Within a leaf (a fixed range of kTallyGrain particles) the kinetic
/// energies run as doubles in slot order; seal() moves them into the exact sums, which join in
/// any order: the energies do not depend on how leaves are grouped into pieces or threads.
struct KickTally {
  double kinetic_translational = 0.0;  ///< (J) this leaf's running sum (until sealed)
  double kinetic_rotational = 0.0;     ///< (J)
  ExactSum translational;              ///< Sealed leaves.
  ExactSum rotational;
  double max_speed2 = 0.0;  ///< (m^2/s^2)
  /// First particle (lowest slot) whose speed or spin surface speed is above the limit or not
  /// a number; all ones if none.
  std::uint64_t first_bad = ~std::uint64_t{0};

  void seal() noexcept {
    translational.add(kinetic_translational);
    rotational.add(kinetic_rotational);
    kinetic_translational = kinetic_rotational = 0.0;
  }
  [[nodiscard]] double translational_energy() const noexcept { return translational.value(); }
  [[nodiscard]] double rotational_energy() const noexcept { return rotational.value(); }

  /// Joins sealed tallies.
  static KickTally join(KickTally a, const KickTally& b) noexcept {
    a.translational = ExactSum::join(a.translational, b.translational);
    a.rotational = ExactSum::join(a.rotational, b.rotational);
    a.max_speed2 = std::max(a.max_speed2, b.max_speed2);
    a.first_bad = std::min(a.first_bad, b.first_bad);
    return a;
  }
};

/// The arrays close_kick touches, as raw pointers taken once per piece (through the
/// ParticleStore's vectors the compiler would reload every data pointer after each store).
struct KickArrays {
  double* __restrict force;
  double* __restrict torque;
  double* __restrict velocity;
  double* __restrict omega;
  const double* __restrict inv_mass;
  const double* __restrict inv_inertia;
  const double* __restrict mass;
  const double* __restrict inertia;
  const double* __restrict target_radius;

  static KickArrays of(ParticleStore& p) noexcept {
    return {raw(p.force),  raw(p.torque),     raw(p.velocity),
            raw(p.omega),  p.inv_mass.data(), p.inv_inertia.data(),
            p.mass.data(), p.inertia.data(),  p.target_radius.data()};
  }
};

/// The new v . v and w . w of a kicked particle.
struct Kicked {
  double v2, w2;
};

/// Closing half kick of particle i with its new force f and torque t (also stored), without a
/// tally: a partitioned finish sums its owned particles' figures itself (OwnedSums).
[[gnu::always_inline]] inline Kicked kick_only(const KickArrays& p, std::size_t i, const V3& f,
                                               const V3& t, double half_dt) noexcept {
  store(p.force, i, f);
  store(p.torque, i, t);
  const V3 v = load(p.velocity, i) + (half_dt * p.inv_mass[i]) * f;
  const V3 w = load(p.omega, i) + (half_dt * p.inv_inertia[i]) * t;
  store(p.velocity, i, v);
  store(p.omega, i, w);
  return {dot(v, v), dot(w, w)};
}

/// Closing half kick of particle i with its new force f and torque t (also stored).
/// limit2 = max_speed^2.
[[gnu::always_inline]] inline void close_kick(const KickArrays& p, std::size_t i, const V3& f,
                                              const V3& t, double half_dt, double limit2,
                                              KickTally& acc) noexcept {
  const auto [v2, w2] = kick_only(p, i, f, t, half_dt);
  acc.kinetic_translational += 0.5 * p.mass[i] * v2;
  acc.kinetic_rotational += 0.5 * p.inertia[i] * w2;
  if (v2 > acc.max_speed2) acc.max_speed2 = v2;
  // A NaN compares false, so !(x <= limit) catches it too. Spin is bounded through the surface
  // speed |w| R.
  const double r = p.target_radius[i];
  if (!(v2 <= limit2) || !(w2 * r * r <= limit2))
    acc.first_bad = std::min<std::uint64_t>(acc.first_bad, i);
}

}  // namespace mgcd::dem::detail
