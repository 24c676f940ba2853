#include "integrator.hpp"

#include <algorithm>

#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/detail/v3.hpp"

namespace mgcd::dem::detail {

namespace {
constexpr std::size_t kGrain = 4096;
}  // namespace

using detail::dot;
using detail::load;
using detail::store;
using detail::V3;

void kick_drift(ParticleStore& p, double dt, double grow_fraction) {
  const double half = 0.5 * dt;
  par::parallel_for(0, p.size(), kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      V3 v = load(p.velocity[i]) + (half * p.inv_mass[i]) * load(p.force[i]);
      store(p.velocity[i], v);
      store(p.omega[i], load(p.omega[i]) + (half * p.inv_inertia[i]) * load(p.torque[i]));
      store(p.position[i], load(p.position[i]) + dt * v);
    }
    if (grow_fraction >= 0.0)
      for (std::size_t i = b; i < e; ++i) p.radius[i] = grow_fraction * p.target_radius[i];
  });
}

KickTally kick(ParticleStore& p, double dt, double max_speed) {
  const double half = 0.5 * dt;
  const double limit2 = max_speed * max_speed;
  return par::reduce(
      std::size_t{0}, p.size(), kGrain, KickTally{},
      [&](std::size_t b, std::size_t e, KickTally acc) {
        double kt = 0.0, kr = 0.0;
        for (std::size_t i = b; i < e; ++i) {
          const V3 v = load(p.velocity[i]) + (half * p.inv_mass[i]) * load(p.force[i]);
          const V3 w = load(p.omega[i]) + (half * p.inv_inertia[i]) * load(p.torque[i]);
          store(p.velocity[i], v);
          store(p.omega[i], w);
          const double v2 = dot(v, v);
          const double w2 = dot(w, w);
          kt += p.mass[i] * v2;
          kr += p.inertia[i] * w2;
          if (v2 > acc.max_speed2) acc.max_speed2 = v2;
          // A NaN compares false, so !(x <= limit) catches it too. Spin is bounded through the
          // surface speed |w| R.
          const double r = p.target_radius[i];
          if (!(v2 <= limit2) || !(w2 * r * r <= limit2))
            acc.first_bad = std::min<std::uint64_t>(acc.first_bad, i);
        }
        acc.kinetic_translational += 0.5 * kt;
        acc.kinetic_rotational += 0.5 * kr;
        return acc;
      },
      [](KickTally a, const KickTally& b) {
        a.kinetic_translational += b.kinetic_translational;
        a.kinetic_rotational += b.kinetic_rotational;
        a.max_speed2 = std::max(a.max_speed2, b.max_speed2);
        a.first_bad = std::min(a.first_bad, b.first_bad);
        return a;
      });
}

}  // namespace mgcd::dem::detail
