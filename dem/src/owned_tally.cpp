#include "owned_tally.hpp"

#include <algorithm>
#include <cmath>

#include "fixed_point.hpp"
#include "integrator.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/detail/v3.hpp"

namespace mgcd::dem::detail {

namespace {

constexpr std::size_t kParticleGrain = 4096;

// Owned particles [b, e)'s share into t, summed in locals (OwnedSums).
void add_particles(const ParticleStore& p, const std::vector<std::uint8_t>& owned,
                   const std::vector<std::uint64_t>& global_slot, std::size_t b, std::size_t e,
                   double limit2, RankTally& t) {
  OwnedSums s;
  for (std::size_t k = b; k < e; ++k)
    if (owned[k]) s.add(p, k, limit2);
  s.into(t, p, global_slot.data());
}

}  // namespace

GhostPairs ghost_pairs(const NeighborState& nb, const std::vector<std::uint8_t>& owned) {
  GhostPairs g;
  g.builds = nb.builds;
  g.listed = nb.pairs.size();
  for (std::size_t q = 0; q < nb.pairs.size(); ++q) {
    if (owned[nb.pairs[q].i] != 0)
      ++g.owned_listed;
    else
      g.pairs.push_back(static_cast<std::uint32_t>(q));
  }
  return g;
}

std::array<std::uint64_t, 2> owned_pair_counts_brute(const NeighborState& nb,
                                                     const std::vector<std::uint8_t>& touched,
                                                     const std::vector<std::uint8_t>& owned) {
  std::array<std::uint64_t, 2> c{0, 0};
  for (std::size_t q = 0; q < nb.pairs.size(); ++q) {
    if (owned[nb.pairs[q].i] == 0) continue;
    ++c[0];
    c[1] += touched[q] != 0 ? 1 : 0;
  }
  return c;
}

RankTally owned_particle_tally(const ParticleStore& p, const std::vector<std::uint8_t>& owned,
                               const std::vector<std::uint64_t>& global_slot, double limit2) {
  return par::reduce(
      std::size_t{0}, p.size(), kParticleGrain, RankTally{},
      [&](std::size_t b, std::size_t e, RankTally t) {
        add_particles(p, owned, global_slot, b, e, limit2, t);
        return t;
      },
      [](RankTally a, const RankTally& b) { return RankTally::join(a, b); });
}

RankTally owned_pair_tally(const GhostPairs& ghost, const std::vector<std::uint8_t>& touched,
                           std::uint64_t all_contacts) {
  std::uint64_t ghost_contacts = 0;
  for (const std::uint32_t q : ghost.pairs) ghost_contacts += touched[q] != 0 ? 1 : 0;
  RankTally t;
  t.listed_pairs = ghost.owned_listed;
  t.contacts = all_contacts - ghost_contacts;
  return t;
}

RankTally owned_tally(const ParticleStore& p, const GhostPairs& ghost,
                      const std::vector<std::uint8_t>& touched, std::uint64_t all_contacts,
                      const std::vector<std::uint8_t>& owned,
                      const std::vector<std::uint64_t>& global_slot, double limit2) {
  // Counts, maxima named by the lowest slot, and fixed-point sums: any split joins exactly.
  return RankTally::join(owned_pair_tally(ghost, touched, all_contacts),
                         owned_particle_tally(p, owned, global_slot, limit2));
}

std::array<double, 2> owned_top_two(const ParticleStore& p, const NeighborState& nb,
                                    const std::vector<std::uint8_t>& owned) {
  // kick_drift's distances: |u|^2 ranked for the particles that did not grow, |u| + growth for
  // the others, then the two square roots joined in (integrator.cpp). Exact maxima.
  struct Moved {
    TopTwo squared, linear;
  };
  const Moved m = par::reduce(
      std::size_t{0}, p.size(), kParticleGrain, Moved{},
      [&](std::size_t b, std::size_t e, Moved acc) {
        for (std::size_t k = b; k < e; ++k) {
          if (!owned[k]) continue;
          add_distance(load(p.position[k]), load(nb.ref_position[k]), p.radius[k], nb.ref_radius[k],
                       acc.squared, acc.linear);
        }
        return acc;
      },
      [](Moved a, const Moved& b) {
        return Moved{TopTwo::join(a.squared, b.squared), TopTwo::join(a.linear, b.linear)};
      });
  TopTwo d = m.linear;
  d.add(std::sqrt(m.squared.first));
  d.add(std::sqrt(m.squared.second));
  return {d.first, d.second};
}

}  // namespace mgcd::dem::detail

namespace mgcd::dem {

RankTally RankTally::join(RankTally a, const RankTally& b) noexcept {
  a.particles += b.particles;
  a.listed_pairs += b.listed_pairs;
  a.contacts += b.contacts;
  a.wall_contacts += b.wall_contacts;
  a.max_overlap = std::max(a.max_overlap, b.max_overlap);
  if (b.max_overlap_ratio > a.max_overlap_ratio ||
      (b.max_overlap_ratio == a.max_overlap_ratio && b.worst_slot < a.worst_slot)) {
    a.max_overlap_ratio = b.max_overlap_ratio;
    a.worst_slot = b.worst_slot;
    a.worst_id = b.worst_id;
  }
  a.kinetic_translational += b.kinetic_translational;
  a.kinetic_rotational += b.kinetic_rotational;
  a.energy_bad += b.energy_bad;
  a.max_speed2 = std::max(a.max_speed2, b.max_speed2);
  if (b.bad_slot < a.bad_slot) {
    a.bad_slot = b.bad_slot;
    a.bad_id = b.bad_id;
    a.bad_speed = b.bad_speed;
    a.bad_spin_speed = b.bad_spin_speed;
  }
  return a;
}

double RankTally::translational_energy() const noexcept {
  return energy_bad > 0 ? std::nan("") : static_cast<double>(kinetic_translational) * 0x1p-64;
}
double RankTally::rotational_energy() const noexcept {
  return energy_bad > 0 ? std::nan("") : static_cast<double>(kinetic_rotational) * 0x1p-64;
}

}  // namespace mgcd::dem
