#include "mgcd/dem/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem {

namespace {
constexpr std::size_t kGrain = 4096;
}  // namespace

double sphere_slab_volume(double zc, double r, double a, double b) noexcept {
  const double lo = std::max(a - zc, -r), hi = std::min(b - zc, r);
  if (!(hi > lo)) return 0.0;
  if (lo == -r && hi == r) return (4.0 / 3.0) * std::numbers::pi * r * r * r;
  auto prim = [r](double u) { return r * r * u - u * u * u / 3.0; };
  return std::numbers::pi * (prim(hi) - prim(lo));
}

double slab_density(const ParticleStore& p, const PackingBox& box, double z_lo, double z_hi) {
  if (!(z_hi > z_lo)) return 0.0;
  const double vol = par::reduce(
      std::size_t{0}, p.size(), kGrain, 0.0,
      [&](std::size_t b, std::size_t e, double acc) {
        for (std::size_t i = b; i < e; ++i)
          acc += sphere_slab_volume(p.position[i].z(), p.radius[i], z_lo, z_hi);
        return acc;
      },
      [](double a, double b) { return a + b; });
  return vol / (box.lx * box.ly * (z_hi - z_lo));
}

PackingDensity packing_density(const ParticleStore& p, const PackingBox& box, double below_top) {
  PackingDensity out;
  out.top = par::reduce(
      std::size_t{0}, p.size(), kGrain, -std::numeric_limits<double>::infinity(),
      [&](std::size_t b, std::size_t e, double acc) {
        for (std::size_t i = b; i < e; ++i) acc = std::max(acc, p.position[i].z() + p.radius[i]);
        return acc;
      },
      [](double a, double b) { return std::max(a, b); });
  out.plane = out.top - below_top;
  out.density = out.plane > 0.0 ? slab_density(p, box, 0.0, out.plane) : 0.0;
  return out;
}

std::vector<double> density_profile(const ParticleStore& p, const PackingBox& box, double dz,
                                    std::size_t bins) {
  std::vector<double> vol = par::reduce(
      std::size_t{0}, p.size(), kGrain, std::vector<double>(bins, 0.0),
      [&](std::size_t b, std::size_t e, std::vector<double> acc) {
        for (std::size_t i = b; i < e; ++i) {
          const double z = p.position[i].z(), r = p.radius[i];
          const double k0 = std::floor((z - r) / dz), k1 = std::floor((z + r) / dz);
          for (double k = std::max(k0, 0.0); k <= k1 && k < static_cast<double>(bins); k += 1.0)
            acc[static_cast<std::size_t>(k)] += sphere_slab_volume(z, r, k * dz, (k + 1.0) * dz);
        }
        return acc;
      },
      [](std::vector<double> a, const std::vector<double>& b) {
        for (std::size_t k = 0; k < a.size(); ++k) a[k] += b[k];
        return a;
      });
  const double cell = box.lx * box.ly * dz;
  for (double& v : vol) v /= cell;
  return vol;
}

Energies energies(const ParticleStore& p, double gravity) {
  return par::reduce(
      std::size_t{0}, p.size(), kGrain, Energies{},
      [&](std::size_t b, std::size_t e, Energies acc) {
        for (std::size_t i = b; i < e; ++i) {
          acc.translational += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
          acc.rotational += 0.5 * p.inertia[i] * p.omega[i].squaredNorm();
          acc.potential += p.mass[i] * gravity * p.position[i].z();
        }
        return acc;
      },
      [](Energies a, const Energies& b) {
        a.translational += b.translational;
        a.rotational += b.rotational;
        a.potential += b.potential;
        return a;
      });
}

ContactStats contact_stats(const ParticleStore& p, const PackingBox& box,
                           std::span<const Pair> pairs) {
  struct Acc {
    std::uint64_t n = 0;
    double max = 0.0, sum = 0.0;
  };
  auto join = [](Acc a, const Acc& b) {
    a.n += b.n;
    a.sum += b.sum;
    a.max = std::max(a.max, b.max);
    return a;
  };
  const Acc pc = par::reduce(
      std::size_t{0}, pairs.size(), kGrain, Acc{},
      [&](std::size_t b, std::size_t e, Acc acc) {
        for (std::size_t q = b; q < e; ++q) {
          // Same touching test as the contact law (squared distances).
          const double sum = p.radius[pairs[q].i] + p.radius[pairs[q].j];
          const double d2 = branch(p, box, pairs[q]).squaredNorm();
          if (d2 < sum * sum) {
            const double ov = sum - std::sqrt(d2);
            ++acc.n;
            acc.sum += ov;
            acc.max = std::max(acc.max, ov);
          }
        }
        return acc;
      },
      join);
  const Acc wc = par::reduce(
      std::size_t{0}, p.size(), kGrain, Acc{},
      [&](std::size_t b, std::size_t e, Acc acc) {
        for (std::size_t i = b; i < e; ++i) {
          const double ov = p.radius[i] - p.position[i].z();
          if (ov > 0.0) {
            ++acc.n;
            acc.sum += ov;
            acc.max = std::max(acc.max, ov);
          }
        }
        return acc;
      },
      join);
  ContactStats s;
  s.pair_contacts = pc.n;
  s.wall_contacts = wc.n;
  s.max_overlap = std::max(pc.max, wc.max);
  const std::uint64_t all = pc.n + wc.n;
  s.mean_overlap = all > 0 ? (pc.sum + wc.sum) / static_cast<double>(all) : 0.0;
  s.coordination = p.size() > 0 ? 2.0 * static_cast<double>(pc.n) / static_cast<double>(p.size()) : 0.0;
  return s;
}

std::vector<std::uint32_t> coordination_numbers(const ParticleStore& p, const PackingBox& box,
                                                std::span<const Pair> pairs, bool include_wall) {
  std::vector<std::uint32_t> z(p.size(), 0);
  for (const Pair& pr : pairs) {
    const double sum = p.radius[pr.i] + p.radius[pr.j];
    if (branch(p, box, pr).squaredNorm() < sum * sum) {
      ++z[pr.i];
      ++z[pr.j];
    }
  }
  if (include_wall)
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.position[i].z() < p.radius[i]) ++z[i];
  return z;
}

}  // namespace mgcd::dem
