#include "forces.hpp"

#include <algorithm>
#include <bit>

#include "lanes.hpp"
#include "owned_tally.hpp"
#include "pieces.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {
constexpr std::size_t kPairGrain = 4096;
}  // namespace

void prepare_pairs(const ContactLaw& law, double mu, const ParticleStore& p, NeighborState& nb,
                   bool stored, PairForces& out) {
  const std::size_t np = nb.pairs.size();
  out.normal_force.resize(np);
  if (stored) {
    out.force.resize(np);
    out.n_cross_ft.resize(np);
  } else {  // (the memory of the reference path's arrays goes back)
    std::vector<Vec3d>().swap(out.force);
    std::vector<Vec3d>().swap(out.n_cross_ft);
  }
  const bool dashpot = law.damping == DampingModel::kLinearDashpot;
  out.eta.resize(dashpot ? np : 0);
  out.touched.resize(np);
  if (out.sum_force.size() != p.size()) {
    out.sum_force.assign(p.size(), Vec3d::Zero());
    out.sum_ncf.assign(p.size(), Vec3d::Zero());
  }
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  const bool frictionless = mu == 0.0;
  const std::uint8_t any_history = par::reduce(
      std::size_t{0}, np, kPairGrain, std::uint8_t{0},
      [&](std::size_t b, std::size_t e, std::uint8_t any) {
        for (std::size_t q = b; q < e; ++q) {
          const std::uint32_t i = nb.pairs[q].i, j = nb.pairs[q].j;
          if (dashpot) out.eta[q] = dashpot_eta(law, p.inv_mass[i] + p.inv_mass[j]);
          // By bits: a history of -0.0 is cleared to +0.0 like any other when the pair is apart.
          Vec3d& h = nb.history[q];
          const std::uint64_t hb = bits(h.x()) | bits(h.y()) | bits(h.z());
          // Without friction the first pass after this writes +0.0 over every history of
          // signed zeros (a renumbering negates the histories of the pairs it turns round,
          // -(+0.0) = -0.0): written now, the pass can skip them all (history_zero).
          if (frictionless && hb != 0 && (hb << 1) == 0) h = Vec3d::Zero();
          out.touched[q] = (frictionless && (hb << 1) == 0) || hb == 0 ? 0 : 1;
          any |= out.touched[q];
        }
        return any;
      },
      [](std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(a | b); });
  out.history_zero = frictionless && any_history == 0;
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

/// Particle k's bottom-wall contact (z < r): adds its force to f and its torque to t. Out of
/// line: only the bottom layer takes it, and the finish's loop keeps its registers.
[[gnu::noinline]] void add_wall(const FinishArgs& a, std::size_t k, double z, double r, V3& f,
                                V3& t, ContactTally& tally) {
  ContactForce cf;
  const ParticleStore& p = a.p;
  (void)wall_contact(a.law, z, r, p.velocity[k], p.omega[k], dashpot_eta(a.law, p.inv_mass[k]),
                     a.mu_wall, a.grow_rate * p.target_radius[k], a.wall_history[k], cf);
  f += load(cf.force);
  t -= r * load(cf.n_cross_ft);
  a.wall.normal_force[k] = cf.normal_force;
  a.wall.touching[k] = 1;
  tally.add(cf.overlap, p.target_radius[k], static_cast<std::uint32_t>(k));
}

[[gnu::noinline]] void open_wall(const FinishArgs& a, std::size_t k) {
  a.wall.touching[k] = 0;
  a.wall.normal_force[k] = 0.0;
  a.wall_history[k].setZero();
}

/// The finish of particles [b, e): sums(k, fxy, fz, txy, tz) writes particle k's pair sums
/// (both sides of a pair get the torque -R (n x F_t): the sums hold n x F_t, scaled here once);
/// then the wall, gravity and the closing half kick. x and y in one D2 lane pair, z alone: the
/// same additions per component, in the same order, as a scalar loop.
template <bool kMasked, class Sums>
[[gnu::always_inline]] inline void finish_range(const FinishArgs& a, std::size_t b, std::size_t e,
                                                Sums&& sums, GatherTally& acc) {
  const KickArrays ka = KickArrays::of(a.p);
  const double* __restrict x = raw(a.p.position);
  const double* __restrict rad = a.p.radius.data();
  const double* __restrict mass = a.p.mass.data();
  const std::uint8_t* __restrict wall_touching = a.wall.touching.data();
  const double grav = a.gravity, hdt = 0.5 * a.dt, lim2 = a.max_speed * a.max_speed;
  const bool do_kick = a.kick;
  [[maybe_unused]] const std::uint8_t* __restrict owned = a.owned;
  [[maybe_unused]] OwnedSums owned_sums;
  for (std::size_t k = b; k < e; ++k) {
    D2 fxy = splat(0.0), txy = splat(0.0);
    double fz = 0.0, tz = 0.0;
    sums(k, fxy, fz, txy, tz);
    if constexpr (kMasked)
      if (owned[k] == 0) continue;
    V3 f{fxy[0], fxy[1], fz}, t{txy[0], txy[1], tz};
    const double r = rad[k];
    t = -r * t;
    const double z = x[3 * k + 2];
    const bool on_wall = z < r;
    if (on_wall)
      add_wall(a, k, z, r, f, t, acc.wall);
    else if (wall_touching[k])  // the wall contact has opened
      open_wall(a, k);
    f.z -= grav * mass[k];
    if (do_kick) {
      if constexpr (kMasked) {
        // (acc.kick stays empty: the step's figures are the owned sums.)
        const Kicked kv = kick_only(ka, k, f, t, hdt);
        owned_sums.add_kicked(k, on_wall, kv.v2, kv.w2, mass[k], ka.inertia[k],
                              ka.target_radius[k], lim2);
      } else {
        close_kick(ka, k, f, t, hdt, lim2, acc.kick);
      }
    } else {
      store(ka.force, k, f);
      store(ka.torque, k, t);
    }
  }
  if constexpr (kMasked)
    if (do_kick) owned_sums.into(acc.owned, a.p, a.global_slot);
}

// finish_range, without the mask's test where there is no partition.
template <class Sums>
[[gnu::always_inline]] inline void finish(const FinishArgs& a, std::size_t b, std::size_t e,
                                          Sums&& sums, GatherTally& acc) {
  if (a.owned != nullptr)
    finish_range<true>(a, b, e, sums, acc);
  else
    finish_range<false>(a, b, e, sums, acc);
}

}  // namespace

GatherTally gather_and_kick(const FinishArgs& a, const Incidence& inc, const PairForces& pf) {
  const std::uint32_t* __restrict i_start = inc.i_start.data();
  const std::uint32_t* __restrict j_start = inc.j_start.data();
  const std::uint32_t* __restrict j_pairs = inc.j_pairs.data();
  const double* __restrict force = raw(pf.force);
  const double* __restrict ncf = raw(pf.n_cross_ft);
  // After a sparse pass the pairs apart are skipped (their +0.0 would change no sum); after a
  // dense one they hold zeros, read branch free.
  const std::uint8_t* __restrict touched = pf.check_touched ? pf.touched.data() : nullptr;
  return par::reduce(
      std::size_t{0}, a.p.size(), kTallyGrain, GatherTally{},
      [&](std::size_t b, std::size_t e, GatherTally acc) {
        auto sums = [&](std::size_t k, D2& fxy, double& fz, D2& txy, double& tz) {
          for (std::uint32_t s = j_start[k], s1 = j_start[k + 1]; s < s1; ++s) {
            const std::size_t q = j_pairs[s];
            if (touched != nullptr && !touched[q]) continue;
            fxy -= load2(force + 3 * q);
            fz -= force[3 * q + 2];
            txy += load2(ncf + 3 * q);
            tz += ncf[3 * q + 2];
          }
          for (std::size_t q = i_start[k], q1 = i_start[k + 1]; q < q1; ++q) {
            if (touched != nullptr && !touched[q]) continue;
            fxy += load2(force + 3 * q);
            fz += force[3 * q + 2];
            txy += load2(ncf + 3 * q);
            tz += ncf[3 * q + 2];
          }
        };
        finish(a, b, e, sums, acc);  // one leaf: [b, e) is a kTallyGrain piece
        acc.kick.seal();
        return acc;
      },
      GatherTally::join);
}

GatherTally finish_from_sums(const FinishArgs& a, std::size_t b, std::size_t e, PairForces& pf,
                             bool torque) {
  double* __restrict sum_f = raw(pf.sum_force);
  double* __restrict sum_t = raw(pf.sum_ncf);
  GatherTally acc;
  auto run = [&]<bool kTorque>() {
    auto sums = [&](std::size_t k, D2& fxy, double& fz, D2& txy, double& tz) {
      // The sums are made; zero them for the next step.
      fxy = load2(sum_f + 3 * k);
      fz = sum_f[3 * k + 2];
      store2(sum_f + 3 * k, splat(0.0));
      sum_f[3 * k + 2] = 0.0;
      if constexpr (kTorque) {
        txy = load2(sum_t + 3 * k);
        tz = sum_t[3 * k + 2];
        store2(sum_t + 3 * k, splat(0.0));
        sum_t[3 * k + 2] = 0.0;
      } else {  // (the scatter left them +0.0)
        txy = splat(0.0);
        tz = 0.0;
      }
    };
    finish(a, b, e, sums, acc);
  };
  if (torque)
    run.template operator()<true>();
  else
    run.template operator()<false>();
  acc.kick.seal();
  return acc;
}

}  // namespace mgcd::dem::detail
