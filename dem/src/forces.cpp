#include "forces.hpp"

#include <algorithm>
#include <bit>

#include "lanes.hpp"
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
  out.touched.resize(np);
  if (out.sum_force.size() != p.size()) {
    out.sum_force.assign(p.size(), Vec3d::Zero());
    out.sum_ncf.assign(p.size(), Vec3d::Zero());
  }
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  par::parallel_for(0, np, kPairGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) {
      const std::uint32_t i = nb.pairs[q].i, j = nb.pairs[q].j;
      out.r_min[q] = std::min(p.target_radius[i], p.target_radius[j]);
      if (dashpot) out.eta[q] = dashpot_eta(law, p.inv_mass[i] + p.inv_mass[j]);
      // By bits: a history of -0.0 is cleared to +0.0 like any other when the pair is apart.
      const Vec3d& h = nb.history[q];
      out.touched[q] = (bits(h.x()) | bits(h.y()) | bits(h.z())) != 0 ? 1 : 0;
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

namespace {

struct WallArgs {
  const ContactLaw& c;
  double mu_wall, grow_rate;
  ParticleStore& p;
  std::vector<Vec3d>& history;
  WallContacts& wall;
};

/// Particle k's bottom-wall contact (z < r): adds its force to f and its torque to t. Out of
/// line: only the bottom layer takes it, and the gather's loop keeps its registers.
[[gnu::noinline]] void add_wall(const WallArgs& w, std::size_t k, double z, double r, V3& f, V3& t,
                                ContactTally& tally) {
  ContactForce cf;
  const ParticleStore& p = w.p;
  (void)wall_contact(w.c, z, r, p.velocity[k], p.omega[k], dashpot_eta(w.c, p.inv_mass[k]),
                     w.mu_wall, w.grow_rate * p.target_radius[k], w.history[k], cf);
  f += load(cf.force);
  t -= r * load(cf.n_cross_ft);
  w.wall.normal_force[k] = cf.normal_force;
  w.wall.touching[k] = 1;
  tally.add(cf.overlap, p.target_radius[k],
            0.5 * w.c.k_n * cf.overlap * cf.overlap + 0.5 * w.c.k_s * w.history[k].squaredNorm(),
            static_cast<std::uint32_t>(k));
}

[[gnu::noinline]] void open_wall(const WallArgs& w, std::size_t k) {
  w.wall.touching[k] = 0;
  w.wall.normal_force[k] = 0.0;
  w.history[k].setZero();
}

/// The gather's arrays as raw pointers, copied into each piece (a local copy: the stores of the
/// loop cannot alias them, so they stay in registers).
struct GatherArrays {
  const std::uint32_t* __restrict i_start;
  const std::uint32_t* __restrict j_start;
  const std::uint32_t* __restrict j_pairs;
  const double* __restrict force;
  const double* __restrict ncf;
  const std::uint8_t* __restrict touched;  ///< Only the pairs flagged here count (else null).
  double* __restrict sum_force;  ///< Scatter mode: the sums made by the forces stage (else null).
  double* __restrict sum_ncf;
  const double* __restrict x;
  const double* __restrict rad;
  const double* __restrict mass;
  const std::uint8_t* __restrict wall_touching;
};

}  // namespace

GatherTally gather_and_kick(const ContactLaw& c, double mu_wall, double grow_rate, double gravity,
                            bool kick, double dt, double max_speed, const Incidence& inc,
                            PairForces& pf, ParticleStore& p, std::vector<Vec3d>& wall_history,
                            WallContacts& wall) {
  const std::size_t n = p.size();
  const double half_dt = 0.5 * dt, limit2 = max_speed * max_speed;
  const GatherArrays arrays{inc.i_start.data(),
                            inc.j_start.data(),
                            inc.j_pairs.data(),
                            raw(pf.force),
                            raw(pf.n_cross_ft),
                            pf.check_touched ? pf.touched.data() : nullptr,
                            pf.scattered ? raw(pf.sum_force) : nullptr,
                            pf.scattered ? raw(pf.sum_ncf) : nullptr,
                            raw(p.position),
                            p.radius.data(),
                            p.mass.data(),
                            wall.touching.data()};
  const WallArgs wall_args{c, mu_wall, grow_rate, p, wall_history, wall};
  return par::reduce(
      std::size_t{0}, n, kParticleGrain, GatherTally{},
      [&](std::size_t b, std::size_t e, GatherTally acc) {
        const GatherArrays g = arrays;
        const KickArrays ka = KickArrays::of(p);
        const double grav = gravity, hdt = half_dt, lim2 = limit2;
        const bool do_kick = kick;
        for (std::size_t k = b; k < e; ++k) {
          // Both sides of a pair get the torque -R (n x F_t): sum n x F_t, scale once. After a
          // dense pass branch free: pairs that do not touch hold zeros (a branch on them would
          // be mispredicted about every other pair in a dense bed); after a sparse one the pairs
          // apart are skipped (their +0.0 would change no sum). x and y in one D2 lane pair, z
          // alone: the same additions per component, in the same order.
          D2 fxy = splat(0.0), txy = splat(0.0);
          double fz = 0.0, tz = 0.0;
          if (g.sum_force != nullptr) {  // scatter mode: the sums are made; zero them after
            fxy = load2(g.sum_force + 3 * k);
            fz = g.sum_force[3 * k + 2];
            txy = load2(g.sum_ncf + 3 * k);
            tz = g.sum_ncf[3 * k + 2];
            store2(g.sum_force + 3 * k, splat(0.0));
            g.sum_force[3 * k + 2] = 0.0;
            store2(g.sum_ncf + 3 * k, splat(0.0));
            g.sum_ncf[3 * k + 2] = 0.0;
          } else {  // after a sparse pass (g.touched set) the pairs apart are skipped
            for (std::uint32_t a = g.j_start[k], a1 = g.j_start[k + 1]; a < a1; ++a) {
              const std::size_t q = g.j_pairs[a];
              if (g.touched != nullptr && !g.touched[q]) continue;
              fxy -= load2(g.force + 3 * q);
              fz -= g.force[3 * q + 2];
              txy += load2(g.ncf + 3 * q);
              tz += g.ncf[3 * q + 2];
            }
            for (std::size_t q = g.i_start[k], q1 = g.i_start[k + 1]; q < q1; ++q) {
              if (g.touched != nullptr && !g.touched[q]) continue;
              fxy += load2(g.force + 3 * q);
              fz += g.force[3 * q + 2];
              txy += load2(g.ncf + 3 * q);
              tz += g.ncf[3 * q + 2];
            }
          }
          V3 f{fxy[0], fxy[1], fz}, t{txy[0], txy[1], tz};
          const double r = g.rad[k];
          t = -r * t;
          const double z = g.x[3 * k + 2];
          if (z < r)
            add_wall(wall_args, k, z, r, f, t, acc.wall);
          else if (g.wall_touching[k])  // the wall contact has opened
            open_wall(wall_args, k);
          f.z -= grav * g.mass[k];
          if (do_kick) {
            close_kick(ka, k, f, t, hdt, lim2, acc.kick);
          } else {
            store(ka.force, k, f);
            store(ka.torque, k, t);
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
