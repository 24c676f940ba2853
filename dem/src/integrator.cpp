#include "integrator.hpp"

#include <cmath>

#include "halo.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {
constexpr std::size_t kGrain =
    2048;  // particles per piece: 8 pieces for 10^4 (two threads balance)
}  // namespace

namespace {

/// Particles whose radius has not changed since the build (all of them once settling) rank by
/// squared displacement: sqrt is monotone, so only the two winners need one.
struct Moved {
  TopTwo squared;  ///< |u|^2 of particles with R = R(build).
  TopTwo linear;   ///< |u| + (R - R(build)) of the others.
  static Moved join(Moved a, const Moved& b) noexcept {
    a.squared = TopTwo::join(a.squared, b.squared);
    a.linear = TopTwo::join(a.linear, b.linear);
    return a;
  }
};

// owned: nullptr, or the slots that move and whose distances count (a rank's own: kMasked).
template <bool kMasked>
Moved kick_drift_range(ParticleStore& p, double dt, double grow_fraction, const NeighborState& nb,
                       const std::uint8_t* owned, std::size_t b, std::size_t e, Moved acc) {
  const double half = 0.5 * dt;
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
  for (std::size_t i = b; i < e; ++i) {
    // (A ghost's state is replaced by its owner's after the drift: not moved here.)
    if constexpr (kMasked)
      if (owned[i] == 0) continue;
    const V3 v = load(vel, i) + (half * inv_m[i]) * load(force, i);
    store(vel, i, v);
    store(om, i, load(om, i) + (half * inv_i[i]) * load(torque, i));
    const V3 x = load(pos, i) + dt * v;
    store(pos, i, x);
    if (grow) rad[i] = grow_fraction * target[i];
    add_distance(x, load(ref_x, i), rad[i], ref_r[i], acc.squared, acc.linear);
  }
  return acc;
}

TopTwo largest(const Moved& moved) {
  TopTwo d = moved.linear;
  d.add(std::sqrt(moved.squared.first));
  d.add(std::sqrt(moved.squared.second));
  return d;
}

}  // namespace

Moved kick_drift_range(ParticleStore& p, double dt, double grow_fraction, const NeighborState& nb,
                       const std::uint8_t* owned, std::size_t b, std::size_t e, Moved acc) {
  return owned != nullptr ? kick_drift_range<true>(p, dt, grow_fraction, nb, owned, b, e, acc)
                          : kick_drift_range<false>(p, dt, grow_fraction, nb, owned, b, e, acc);
}

TopTwo kick_drift(ParticleStore& p, double dt, double grow_fraction, const NeighborState& nb,
                  const std::uint8_t* owned) {
  return largest(par::reduce(
      std::size_t{0}, p.size(), kGrain, Moved{},
      [&](std::size_t b, std::size_t e, Moved acc) {
        return kick_drift_range(p, dt, grow_fraction, nb, owned, b, e, acc);
      },
      Moved::join));
}

TopTwo kick_drift(ParticleStore& p, double dt, double grow_fraction, const NeighborState& nb,
                  const std::vector<std::uint32_t>& first, const std::uint8_t* owned,
                  CutHalo* halo) {
  // The top two are exact maxima: any cut, joined in any order, gives the same two numbers.
  const std::size_t pieces = first.size() - 1;
  std::vector<Moved> moved(pieces);  // (a few entries: one per piece)
  par::for_pieces(pieces, [&](std::size_t m) {
    moved[m] = kick_drift_range(p, dt, grow_fraction, nb, owned, first[m], first[m + 1], Moved{});
    if (halo != nullptr) halo->write(p, m);
  });
  if (halo != nullptr) halo->current = true;
  Moved all;
  for (const Moved& m : moved) all = Moved::join(all, m);
  return largest(all);
}

}  // namespace mgcd::dem::detail
