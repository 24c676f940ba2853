#include "forces.hpp"

#include <algorithm>

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {
constexpr std::size_t kPairGrain = 4096;
constexpr std::size_t kParticleGrain = 2048;
}  // namespace

ContactTally compute_pair_forces(const ContactLaw& law, double mu, double grow_rate,
                                 const ParticleStore& p,
                                 const PackingBox& box, NeighborState& nb, PairForces& out) {
  const std::size_t np = nb.pairs.size();
  out.force.resize(np);
  out.n_cross_ft.resize(np);
  const double half_ks = 0.5 * law.k_s, half_kn = 0.5 * law.k_n;
  return par::reduce(
      std::size_t{0}, np, kPairGrain, ContactTally{},
      [&](std::size_t b, std::size_t e, ContactTally acc) {
        ContactForce cf;
        for (std::size_t q = b; q < e; ++q) {
          const Pair& pr = nb.pairs[q];
          const std::uint32_t i = pr.i, j = pr.j;
          Vec3d d = p.position[i] - p.position[j];
          if (pr.shift[0] != 0) d.x() -= pr.shift[0] * box.lx;
          if (pr.shift[1] != 0) d.y() -= pr.shift[1] * box.ly;
          if (pair_contact(law, d, p.radius[i], p.radius[j], p.velocity[i], p.velocity[j],
                           p.omega[i], p.omega[j], p.inv_mass[i], p.inv_mass[j], mu,
                           grow_rate * (p.target_radius[i] + p.target_radius[j]), nb.history[q],
                           cf)) {
            out.force[q] = cf.force;
            out.n_cross_ft[q] = cf.n_cross_ft;
            const double rmin = std::min(p.target_radius[i], p.target_radius[j]);
            acc.add(cf.overlap, cf.overlap / rmin,
                    half_kn * cf.overlap * cf.overlap + half_ks * nb.history[q].squaredNorm(), i);
          } else {
            out.force[q].setZero();
            out.n_cross_ft[q].setZero();
          }
        }
        return acc;
      },
      ContactTally::join);
}

ContactTally gather_forces(const ContactLaw& law, double mu_wall, double grow_rate, double gravity,
                           const Incidence& inc, const PairForces& pf, ParticleStore& p,
                           std::vector<Vec3d>& wall_history, std::vector<double>& wall_normal) {
  const std::size_t n = p.size();
  wall_normal.resize(n);
  const double half_ks = 0.5 * law.k_s, half_kn = 0.5 * law.k_n;
  return par::reduce(
      std::size_t{0}, n, kParticleGrain, ContactTally{},
      [&](std::size_t b, std::size_t e, ContactTally acc) {
        ContactForce cf;
        for (std::size_t k = b; k < e; ++k) {
          Vec3d f = Vec3d::Zero(), t = Vec3d::Zero();
          // Torques: both sides of a pair get -R (n x F_t); sum the lever arms' factor once.
          const std::uint32_t* it = inc.entries.data() + inc.offsets[k];
          const std::uint32_t* end = inc.entries.data() + inc.offsets[k + 1];
          for (; it != end; ++it) {
            const std::uint32_t q = *it >> 1;
            if (*it & 1u) {
              f -= pf.force[q];
            } else {
              f += pf.force[q];
            }
            t += pf.n_cross_ft[q];
          }
          const double r = p.radius[k];
          t *= -r;
          double wn = 0.0;
          if (wall_contact(law, p.position[k].z(), r, p.velocity[k], p.omega[k], p.inv_mass[k],
                           mu_wall, grow_rate * p.target_radius[k], wall_history[k], cf)) {
            f += cf.force;
            t -= r * cf.n_cross_ft;
            wn = cf.normal_force;
            acc.add(cf.overlap, cf.overlap / p.target_radius[k],
                    half_kn * cf.overlap * cf.overlap + half_ks * wall_history[k].squaredNorm(),
                    static_cast<std::uint32_t>(k));
          }
          wall_normal[k] = wn;
          f.z() -= gravity * p.mass[k];
          p.force[k] = f;
          p.torque[k] = t;
        }
        return acc;
      },
      ContactTally::join);
}

}  // namespace mgcd::dem::detail
