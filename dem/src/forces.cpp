#include "forces.hpp"

#include <algorithm>

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {
constexpr std::size_t kPairGrain = 4096;
constexpr std::size_t kParticleGrain = 2048;
}  // namespace

void prepare_pairs(const ContactLaw& law, const ParticleStore& p, const NeighborState& nb,
                   PairForces& out) {
  const std::size_t np = nb.pairs.size();
  out.force.resize(np);
  out.n_cross_ft.resize(np);
  out.r_min.resize(np);
  const bool dashpot = law.damping == DampingModel::kLinearDashpot;
  out.eta.resize(dashpot ? np : 0);
  par::parallel_for(0, np, kPairGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) {
      const std::uint32_t i = nb.pairs[q].i, j = nb.pairs[q].j;
      out.r_min[q] = std::min(p.target_radius[i], p.target_radius[j]);
      if (dashpot) out.eta[q] = dashpot_eta(law, p.inv_mass[i] + p.inv_mass[j]);
    }
  });
}

void WallContacts::prepare(const std::vector<Vec3d>& history) {
  normal_force.assign(history.size(), 0.0);
  touching.resize(history.size());
  for (std::size_t k = 0; k < history.size(); ++k) {
    const Vec3d& h = history[k];
    touching[k] = (h.x() != 0.0 || h.y() != 0.0 || h.z() != 0.0) ? 1 : 0;
  }
}

ContactTally compute_pair_forces(const ContactLaw& c, double mu, double grow_rate,
                                 const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                                 PairForces& out) {
  const std::size_t np = nb.pairs.size();
  const bool dashpot = c.damping == DampingModel::kLinearDashpot;
  const double half_ks = 0.5 * c.k_s, half_kn = 0.5 * c.k_n;
  const double* __restrict x = raw(p.position);
  const double* __restrict v = raw(p.velocity);
  const double* __restrict w = raw(p.omega);
  const double* __restrict rad = p.radius.data();
  const double* __restrict target = p.target_radius.data();
  const Pair* __restrict pairs = nb.pairs.data();
  double* __restrict hist_all = raw(nb.history);
  double* __restrict force = raw(out.force);
  double* __restrict ncf = raw(out.n_cross_ft);
  const double* __restrict eta = out.eta.data();
  const double* __restrict rmin = out.r_min.data();
  // Each piece runs in blocks of kBlock pairs, in two passes: the touching test and normals
  // (short independent iterations: the CPU overlaps the square roots and divisions of several
  // pairs), then the rest of the law for the pairs that touch.
  constexpr std::size_t kBlock = 128;
  return par::reduce(
      std::size_t{0}, np, kPairGrain, ContactTally{},
      [&](std::size_t b, std::size_t e, ContactTally acc) {
        std::uint32_t touch[kBlock], pi[kBlock], pj[kBlock];
        V3 normal[kBlock];
        double overlap[kBlock];
        const V3 zero{0.0, 0.0, 0.0};
        for (std::size_t b0 = b; b0 < e; b0 += kBlock) {
          const std::size_t b1 = std::min(e, b0 + kBlock);
          // Step 1: who touches, normals and overlaps.
          std::size_t nt = 0;
          for (std::size_t q = b0; q < b1; ++q) {
            const Pair pr = pairs[q];
            V3 d = load(x, pr.i) - load(x, pr.j);
            if (pr.shift[0] != 0) d.x -= pr.shift[0] * box.lx;
            if (pr.shift[1] != 0) d.y -= pr.shift[1] * box.ly;
            if (law::normal(d, rad[pr.i] + rad[pr.j], normal[nt], overlap[nt])) {
              pi[nt] = pr.i;
              pj[nt] = pr.j;
              touch[nt++] = static_cast<std::uint32_t>(q);
            } else {  // apart: no force, and the history ends (the contact has opened)
              store(hist_all, q, zero);
              store(force, q, zero);
              store(ncf, q, zero);
            }
          }
          // Steps 2 and 3: springs, damping, the Coulomb cap (a branch taken only by sliding
          // contacts, few in a bed at rest), the outputs.
          for (std::size_t t = 0; t < nt; ++t) {
            const std::size_t q = touch[t];
            const std::uint32_t i = pi[t], j = pj[t];
            const V3 vc = law::contact_velocity(normal[t], rad[i], rad[j], load(v, i), load(v, j),
                                                load(w, i), load(w, j));
            V3 h = load(hist_all, q), ft;
            double fn, cap, ft2;
            // (0 * anything is 0: skipping the product outside the growing stage is exact.)
            const double growth = grow_rate != 0.0 ? grow_rate * (target[i] + target[j]) : 0.0;
            if (law::spring(c, normal[t], overlap[t], vc, dashpot ? eta[q] : 0.0, mu, growth, h,
                            fn, ft, cap, ft2))
              law::coulomb_cap(cap, ft2, ft, h);
            V3 f, nt_ft;
            law::output(normal[t], fn, ft, f, nt_ft);
            store(force, q, f);
            store(ncf, q, nt_ft);
            store(hist_all, q, h);
            acc.add(overlap[t], rmin[q],
                    half_kn * overlap[t] * overlap[t] + half_ks * dot(h, h), i);
          }
        }
        return acc;
      },
      ContactTally::join);
}

GatherTally gather_and_kick(const ContactLaw& c, double mu_wall, double grow_rate, double gravity,
                            bool kick, double dt, double max_speed, const Incidence& inc,
                            const PairForces& pf, ParticleStore& p,
                            std::vector<Vec3d>& wall_history, WallContacts& wall) {
  const std::size_t n = p.size();
  const double half_ks = 0.5 * c.k_s, half_kn = 0.5 * c.k_n;
  const double half_dt = 0.5 * dt, limit2 = max_speed * max_speed;
  const std::uint32_t* __restrict offsets = inc.offsets.data();
  const std::uint32_t* __restrict entries = inc.entries.data();
  const double* __restrict force = raw(pf.force);
  const double* __restrict ncf = raw(pf.n_cross_ft);
  const double* __restrict x = raw(p.position);
  const double* __restrict rad = p.radius.data();
  const double* __restrict mass = p.mass.data();
  return par::reduce(
      std::size_t{0}, n, kParticleGrain, GatherTally{},
      [&](std::size_t b, std::size_t e, GatherTally acc) {
        ContactForce cf;
        for (std::size_t k = b; k < e; ++k) {
          V3 f{0.0, 0.0, 0.0}, t{0.0, 0.0, 0.0};
          // Both sides of a pair get the torque -R (n x F_t): sum n x F_t, scale once. Branch
          // free: pairs that do not touch hold zeros, and f - F is f + (-1) F bit for bit (a
          // branch on either would be mispredicted about every other pair in a dense bed).
          for (std::uint32_t a = offsets[k], a1 = offsets[k + 1]; a < a1; ++a) {
            const std::uint32_t en = entries[a], q = en >> 1;
            const double sign = 1.0 - 2.0 * static_cast<double>(en & 1u);
            f += sign * load(force, q);
            t += load(ncf, q);
          }
          const double r = rad[k];
          t = -r * t;
          const double z = x[3 * k + 2];
          if (z < r) {
            (void)wall_contact(c, z, r, p.velocity[k], p.omega[k],
                               dashpot_eta(c, p.inv_mass[k]), mu_wall,
                               grow_rate * p.target_radius[k], wall_history[k], cf);
            f += load(cf.force);
            t -= r * load(cf.n_cross_ft);
            wall.normal_force[k] = cf.normal_force;
            wall.touching[k] = 1;
            acc.wall.add(cf.overlap, p.target_radius[k],
                         half_kn * cf.overlap * cf.overlap +
                             half_ks * wall_history[k].squaredNorm(),
                         static_cast<std::uint32_t>(k));
          } else if (wall.touching[k]) {  // the wall contact has opened
            wall.touching[k] = 0;
            wall.normal_force[k] = 0.0;
            wall_history[k].setZero();
          }
          f.z -= gravity * mass[k];
          if (kick) {
            close_kick(p, k, f, t, half_dt, limit2, acc.kick);
          } else {
            store(p.force[k], f);
            store(p.torque[k], t);
          }
        }
        return acc;
      },
      [](GatherTally a, const GatherTally& b) {
        a.wall = ContactTally::join(a.wall, b.wall);
        a.kick = KickTally::join(a.kick, b.kick);
        return a;
      });
}

}  // namespace mgcd::dem::detail
