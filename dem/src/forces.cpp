#include "forces.hpp"

#include <algorithm>

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {
using detail::V3;
constexpr std::size_t kPairGrain = 4096;
constexpr std::size_t kParticleGrain = 2048;
}  // namespace

void prepare_pairs(const ContactLaw& law, const ParticleStore& p, const NeighborState& nb,
                   PairForces& out) {
  const std::size_t np = nb.pairs.size();
  out.force.resize(np);
  out.n_cross_ft.resize(np);
  if (law.damping != DampingModel::kLinearDashpot) {
    out.eta.clear();
    return;
  }
  out.eta.resize(np);
  par::parallel_for(0, np, kPairGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q)
      out.eta[q] = dashpot_eta(law, p.inv_mass[nb.pairs[q].i] + p.inv_mass[nb.pairs[q].j]);
  });
}

ContactTally compute_pair_forces(const ContactLaw& c, double mu, double grow_rate,
                                 const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                                 PairForces& out) {
  using detail::load;
  using detail::store;
  const std::size_t np = nb.pairs.size();
  const bool dashpot = c.damping == DampingModel::kLinearDashpot;
  const double half_ks = 0.5 * c.k_s, half_kn = 0.5 * c.k_n;
  // Each piece runs in blocks of kBlock pairs through the law's steps (contact_model.hpp), one
  // pass per step: short independent iterations let the CPU overlap the square roots and
  // divisions of several contacts, which one long iteration per contact serializes.
  constexpr std::size_t kBlock = 128;
  return par::reduce(
      std::size_t{0}, np, kPairGrain, ContactTally{},
      [&](std::size_t b, std::size_t e, ContactTally acc) {
        std::uint32_t touch[kBlock], slide[kBlock];
        V3 normal[kBlock], tangential[kBlock], hist[kBlock];
        double overlap[kBlock], fn[kBlock], cap[kBlock], ft2[kBlock];
        for (std::size_t b0 = b; b0 < e; b0 += kBlock) {
          const std::size_t b1 = std::min(e, b0 + kBlock);
          // Step 1: who touches, normals and overlaps.
          std::size_t nt = 0;
          for (std::size_t q = b0; q < b1; ++q) {
            const Pair& pr = nb.pairs[q];
            V3 d = load(p.position[pr.i]) - load(p.position[pr.j]);
            if (pr.shift[0] != 0) d.x -= pr.shift[0] * box.lx;
            if (pr.shift[1] != 0) d.y -= pr.shift[1] * box.ly;
            if (law::normal(d, p.radius[pr.i] + p.radius[pr.j], normal[nt], overlap[nt])) {
              touch[nt++] = static_cast<std::uint32_t>(q);
            } else {
              nb.history[q].setZero();  // the contact has opened
              out.force[q].setZero();
              out.n_cross_ft[q].setZero();
            }
          }
          // Step 2: springs and damping.
          std::size_t ns = 0;
          for (std::size_t t = 0; t < nt; ++t) {
            const std::size_t q = touch[t];
            const std::uint32_t i = nb.pairs[q].i, j = nb.pairs[q].j;
            const V3 vc = law::contact_velocity(normal[t], p.radius[i], p.radius[j],
                                                load(p.velocity[i]), load(p.velocity[j]),
                                                load(p.omega[i]), load(p.omega[j]));
            hist[t] = load(nb.history[q]);
            if (law::spring(c, normal[t], overlap[t], vc, dashpot ? out.eta[q] : 0.0, mu,
                            grow_rate * (p.target_radius[i] + p.target_radius[j]), hist[t], fn[t],
                            tangential[t], cap[t], ft2[t]))
              slide[ns++] = static_cast<std::uint32_t>(t);
          }
          // Step 3: the sliding contacts' Coulomb cap.
          for (std::size_t s = 0; s < ns; ++s) {
            const std::size_t t = slide[s];
            law::coulomb_cap(cap[t], ft2[t], tangential[t], hist[t]);
          }
          for (std::size_t t = 0; t < nt; ++t) {
            const std::size_t q = touch[t];
            V3 f, nt_ft;
            law::output(normal[t], fn[t], tangential[t], f, nt_ft);
            store(out.force[q], f);
            store(out.n_cross_ft[q], nt_ft);
            store(nb.history[q], hist[t]);
            const Pair& pr = nb.pairs[q];
            acc.add(overlap[t], std::min(p.target_radius[pr.i], p.target_radius[pr.j]),
                    half_kn * overlap[t] * overlap[t] + half_ks * detail::dot(hist[t], hist[t]),
                    pr.i);
          }
        }
        return acc;
      },
      ContactTally::join);
}

ContactTally gather_forces(const ContactLaw& c, double mu_wall, double grow_rate, double gravity,
                           const Incidence& inc, const PairForces& pf, ParticleStore& p,
                           std::vector<Vec3d>& wall_history, std::vector<double>& wall_normal) {
  using detail::load;
  using detail::store;
  const std::size_t n = p.size();
  wall_normal.resize(n);
  const double half_ks = 0.5 * c.k_s, half_kn = 0.5 * c.k_n;
  return par::reduce(
      std::size_t{0}, n, kParticleGrain, ContactTally{},
      [&](std::size_t b, std::size_t e, ContactTally acc) {
        ContactForce cf;
        for (std::size_t k = b; k < e; ++k) {
          V3 f{0.0, 0.0, 0.0}, t{0.0, 0.0, 0.0};
          // Both sides of a pair get the torque -R (n x F_t): sum n x F_t, scale once.
          const std::uint32_t* it = inc.entries.data() + inc.offsets[k];
          const std::uint32_t* end = inc.entries.data() + inc.offsets[k + 1];
          for (; it != end; ++it) {
            const std::uint32_t q = *it >> 1;
            if (*it & 1u) {
              f -= load(pf.force[q]);
            } else {
              f += load(pf.force[q]);
            }
            t += load(pf.n_cross_ft[q]);
          }
          const double r = p.radius[k];
          t = -r * t;
          double wn = 0.0;
          if (p.position[k].z() < r &&
              wall_contact(c, p.position[k].z(), r, p.velocity[k], p.omega[k],
                           dashpot_eta(c, p.inv_mass[k]), mu_wall, grow_rate * p.target_radius[k],
                           wall_history[k], cf)) {
            f += load(cf.force);
            t -= r * load(cf.n_cross_ft);
            wn = cf.normal_force;
            acc.add(cf.overlap, p.target_radius[k],
                    half_kn * cf.overlap * cf.overlap + half_ks * wall_history[k].squaredNorm(),
                    static_cast<std::uint32_t>(k));
          } else {
            wall_history[k].setZero();
          }
          wall_normal[k] = wn;
          f.z -= gravity * p.mass[k];
          store(p.force[k], f);
          store(p.torque[k], t);
        }
        return acc;
      },
      ContactTally::join);
}

}  // namespace mgcd::dem::detail
