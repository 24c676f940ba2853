#include "integrator.hpp"

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {
constexpr std::size_t kGrain = 4096;
}  // namespace

bool kick_drift(ParticleStore& p, double dt, double grow_fraction, const NeighborState& nb,
                double skin) {
  const double half = 0.5 * dt, half_skin = 0.5 * skin;
  const bool grow = grow_fraction >= 0.0;
  double* __restrict pos = raw(p.position);
  double* __restrict vel = raw(p.velocity);
  double* __restrict om = raw(p.omega);
  const double* __restrict force = raw(p.force);
  const double* __restrict torque = raw(p.torque);
  const double* __restrict inv_m = p.inv_mass.data();
  const double* __restrict inv_i = p.inv_inertia.data();
  double* __restrict rad = p.radius.data();
  const double* __restrict target = p.target_radius.data();
  const double* __restrict ref_x = raw(nb.ref_position);
  const double* __restrict ref_r = nb.ref_radius.data();
  const int moved = par::reduce(
      std::size_t{0}, p.size(), kGrain, 0,
      [&](std::size_t b, std::size_t e, int acc) {
        for (std::size_t i = b; i < e; ++i) {
          const V3 v = load(vel, i) + (half * inv_m[i]) * load(force, i);
          store(vel, i, v);
          store(om, i, load(om, i) + (half * inv_i[i]) * load(torque, i));
          const V3 x = load(pos, i) + dt * v;
          store(pos, i, x);
          if (grow) rad[i] = grow_fraction * target[i];
          // The list holds every pair within R_i + R_j + skin at the build: it stays valid while
          // each particle's displacement plus radius growth is at most skin / 2.
          const double room = half_skin - (rad[i] - ref_r[i]);
          const V3 u = x - load(ref_x, i);
          acc |= (room < 0.0 || dot(u, u) > room * room) ? 1 : 0;
        }
        return acc;
      },
      [](int a, int b) { return a | b; });
  return moved != 0;
}

}  // namespace mgcd::dem::detail
