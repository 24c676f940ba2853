#pragma once
/// The contact law of the paper's Sec. IV.A (Eqs. 11-16), made precise in docs/architecture.md
/// ("Physics: Eq. 14's sign", "Physics: the missing mu"). Pure
/// inline functions of one contact, shared by the sphere-sphere and the sphere-wall paths and
/// by the closed-form tests. Thread-safe: no state besides the history the caller hands in.
///
/// Conventions for a contact of i with j (or with the wall): n = (x_i - x_j) / |x_i - x_j|
/// points from j to i; the overlap xi_n = R_i + R_j - |x_i - x_j| > 0; the force returned acts
/// on i (-force on j). The branch vector of i to the contact point is -R_i n, of j +R_j n; so the
/// torques are T_i = -R_i (n x F_t) and T_j = -R_j (n x F_t): the kernel returns n x F_t once.

#include <cmath>

#include "mgcd/dem/detail/v3.hpp"
#include "mgcd/dem/params.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

/// The constants of the law, derived once from DemParams.
struct ContactLaw {
  double k_n = 0.0;
  double k_s = 0.0;
  double gamma_n = 0.0;     ///< kHysteretic.
  double eta_factor = 0.0;  ///< kLinearDashpot: eta = eta_factor sqrt(m_eff), 2 zeta sqrt(k_n).
  double dt = 0.0;          ///< Integrates the tangential history.
  DampingModel damping = DampingModel::kHysteretic;

  [[nodiscard]] static ContactLaw from(const DemParams& p) noexcept {
    ContactLaw c;
    c.k_n = p.k_n;
    c.k_s = p.k_s;
    c.gamma_n = p.gamma_n;
    c.eta_factor = 2.0 * dashpot_zeta(p.restitution) * std::sqrt(p.k_n);
    c.dt = p.dt;
    c.damping = p.damping;
    return c;
  }
};

/// What one touching contact does.
struct ContactForce {
  Vec3d force = Vec3d::Zero();        ///< On i (N): normal + tangential.
  Vec3d n_cross_ft = Vec3d::Zero();   ///< n x F_t (N); T_i = -R_i * this, T_j = -R_j * this.
  double overlap = 0.0;               ///< xi_n (m).
  double normal_force = 0.0;          ///< Signed total normal force along n (N); > 0 repulsive.
};

/// Dashpot coefficient eta = 2 zeta sqrt(m_eff k_n) (N s/m) of a contact with 1/m_eff =
/// inv_m_eff; 0 under the hysteretic law, which does not use it. The force stage caches it per
/// listed pair, so that a step does not pay a square root and a division per contact for it.
[[nodiscard]] inline double dashpot_eta(const ContactLaw& law, double inv_m_eff) noexcept {
  return law.damping == DampingModel::kLinearDashpot ? law.eta_factor / std::sqrt(inv_m_eff)
                                                     : 0.0;
}

/// The law in three steps, so that the force stage can run each over a block of contacts
/// (short independent iterations keep the square roots and divisions of several contacts in
/// flight); pair_contact and wall_contact chain them for one contact. Same arithmetic either
/// way, so the results are bitwise the same. Written on detail::V3 (see v3.hpp for why).
namespace law {

using detail::V3;

/// Step 1: touching test and normal of a pair with branch vector d and radius sum `sum`.
/// False when the spheres do not overlap.
[[gnu::always_inline]] inline bool normal(const V3& d, double sum, V3& n,
                                          double& overlap) noexcept {
  const double d2 = detail::dot(d, d);
  if (!(d2 < sum * sum)) return false;
  const double dist = std::sqrt(d2);
  // Coincident centres (possible only at the start of growth): any fixed normal will do.
  if (dist > 0.0) {
    const double inv = 1.0 / dist;
    n = inv * d;
  } else {
    n = V3{0.0, 0.0, 1.0};
  }
  overlap = sum - dist;
  return true;
}

/// Relative velocity of i's contact point with respect to j's: (v_i - R_i w_i x n) -
/// (v_j + R_j w_j x n).
[[gnu::always_inline]] inline V3 contact_velocity(const V3& n, double r_i, double r_j,
                                                  const V3& v_i, const V3& v_j, const V3& w_i,
                                                  const V3& w_j) noexcept {
  return (v_i - v_j) - detail::cross(r_i * w_i + r_j * w_j, n);
}

/// Step 2: normal force and the tangential spring before the Coulomb cap, for a touching
/// contact with unit normal n, overlap xi_n > 0, relative contact-point velocity vc, dashpot
/// coefficient eta (dashpot_eta), friction mu. `h` (the tangential spring xi_s, m) is updated
/// in place. Returns true when |F_t| exceeds the cap mu |F_n| (then step 3 must run).
///
/// `growth` (m/s) is dR_i/dt + dR_j/dt, nonzero only in the growing stage: the damping acts on
/// the rate of the overlap itself (Eq. 14: sgn(dxi_n/dt)), dxi_n/dt = growth - v_n, so two
/// spheres growing into each other at rest are loading, not neutral. With constant radii this
/// v_n = (v_i - v_j) . n exactly.
[[gnu::always_inline]] inline bool spring(const ContactLaw& c, const V3& n, double overlap,
                                          const V3& vc, double eta, double mu, double growth,
                                          V3& h, double& fn, V3& ft, double& cap,
                                          double& ft2) noexcept {
  const double vn = detail::dot(vc, n);  // > 0: centres separating
  const double vsep = vn - growth;       // > 0: overlap shrinking (unloading)
  const double spring = c.k_n * overlap;
  if (c.damping == DampingModel::kHysteretic) {
    // Eq. 14 with the dissipating sign: |F_cn| (1 - gamma_n sgn(-dxi/dt)), never attractive.
    const double sgn = vsep > 0.0 ? 1.0 : (vsep < 0.0 ? -1.0 : 0.0);
    fn = spring * (1.0 - c.gamma_n * sgn);
  } else {
    fn = spring - eta * vsep;
  }
  if (mu == 0.0) {
    // Frictionless (the paper's reproduction): the cap is 0, so is the spring.
    h = V3{0.0, 0.0, 0.0};
    ft = h;
    cap = 0.0;
    ft2 = 0.0;
    return false;
  }
  // Tangential spring (Eqs. 15-16): the old history is projected into the current tangent
  // plane, then this step's slip is added. (Projection shortens it by 1 - theta^2/2 for a
  // normal turning by theta in a step, ~1e-8 here; LIGGGHTS and LAMMPS gran/hooke/history do
  // not restore the length either.)
  const V3 vs = vc - vn * n;
  h -= detail::dot(h, n) * n;
  h += c.dt * vs;
  ft = -c.k_s * h;
  cap = mu * std::fabs(fn);
  ft2 = detail::dot(ft, ft);
  return ft2 > cap * cap;
}

/// Step 3: Coulomb cap and Cundall-Strack rescale: the spring is shortened to the sliding force.
[[gnu::always_inline]] inline void coulomb_cap(double cap, double ft2, V3& ft, V3& h) noexcept {
  const double scale = cap / std::sqrt(ft2);
  ft = scale * ft;
  h = scale * h;
}

/// Total force on i and n x F_t.
[[gnu::always_inline]] inline void output(const V3& n, double fn, const V3& ft, V3& force,
                                          V3& n_cross_ft) noexcept {
  force = fn * n + ft;
  n_cross_ft = detail::cross(n, ft);
}

/// Steps 2 and 3 and the output for one touching contact.
[[gnu::always_inline]] inline void respond(const ContactLaw& c, const V3& n, double overlap,
                                           const V3& vc, double eta, double mu, double growth,
                                           Vec3d& history, ContactForce& out) noexcept {
  double fn, cap, ft2;
  V3 ft, h = detail::load(history);
  if (spring(c, n, overlap, vc, eta, mu, growth, h, fn, ft, cap, ft2)) coulomb_cap(cap, ft2, ft, h);
  detail::store(history, h);
  V3 f, t;
  output(n, fn, ft, f, t);
  out.force = detail::to_eigen(f);
  out.n_cross_ft = detail::to_eigen(t);
  out.overlap = overlap;
  out.normal_force = fn;
}

}  // namespace law

/// Sphere-sphere contact. d = x_i - (x_j + shift L) is the branch vector between the centres;
/// eta = dashpot_eta(law, 1/m_i + 1/m_j); growth = dR_i/dt + dR_j/dt (0 outside growing).
/// Returns false (and clears the history: the contact has opened) when they do not overlap.
inline bool pair_contact(const ContactLaw& c, const Vec3d& d, double r_i, double r_j,
                         const Vec3d& v_i, const Vec3d& v_j, const Vec3d& w_i, const Vec3d& w_j,
                         double eta, double mu, double growth, Vec3d& history,
                         ContactForce& out) noexcept {
  detail::V3 n;
  double overlap;
  if (!law::normal(detail::load(d), r_i + r_j, n, overlap)) {
    history.setZero();
    return false;
  }
  const detail::V3 vc = law::contact_velocity(n, r_i, r_j, detail::load(v_i), detail::load(v_j),
                                              detail::load(w_i), detail::load(w_j));
  law::respond(c, n, overlap, vc, eta, mu, growth, history, out);
  return true;
}

/// Sphere-bottom wall contact (wall z = 0, infinite mass and radius, at rest): n = +z,
/// overlap R - z; eta = dashpot_eta(law, 1/m); growth = dR/dt. Returns false (and clears the
/// history) when the sphere does not touch it.
inline bool wall_contact(const ContactLaw& c, double z, double r, const Vec3d& v, const Vec3d& w,
                         double eta, double mu, double growth, Vec3d& history,
                         ContactForce& out) noexcept {
  if (!(z < r)) {
    history.setZero();
    return false;
  }
  const detail::V3 n{0.0, 0.0, 1.0};
  const detail::V3 vc = detail::load(v) - r * detail::cross(detail::load(w), n);
  law::respond(c, n, r - z, vc, eta, mu, growth, history, out);
  return true;
}

}  // namespace mgcd::dem
