#pragma once
/// The contact law of the paper's Sec. IV.A (Eqs. 11-16), made precise by DESIGN.md. Pure
/// inline functions of one contact, shared by the sphere-sphere and the sphere-wall paths and
/// by the closed-form tests. Thread-safe: no state besides the history the caller hands in.
///
/// Conventions for a contact of i with j (or with the wall): n = (x_i - x_j) / |x_i - x_j|
/// points from j to i; the overlap xi_n = R_i + R_j - |x_i - x_j| > 0; the force returned acts
/// on i (-force on j). The branch vector of i to the contact point is -R_i n, of j +R_j n; so the
/// torques are T_i = -R_i (n x F_t) and T_j = -R_j (n x F_t): the kernel returns n x F_t once.

#include <cmath>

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

/// Normal and tangential response of a touching contact with unit normal n, overlap xi_n > 0,
/// relative velocity vc of i's contact point with respect to j's, reduced mass 1/inv_m_eff,
/// friction mu; `history` is the tangential spring xi_s (m), updated in place.
///
/// `growth` (m/s) is dR_i/dt + dR_j/dt, nonzero only in the growing stage: the damping acts on
/// the rate of the overlap itself (Eq. 14: sgn(dxi_n/dt)), dxi_n/dt = growth - v_n, so two
/// spheres growing into each other at rest are loading, not neutral. With constant radii this
/// is DESIGN.md's v_n = (v_i - v_j) . n exactly.
inline void contact_response(const ContactLaw& law, const Vec3d& n, double overlap,
                             const Vec3d& vc, double inv_m_eff, double mu, double growth,
                             Vec3d& history, ContactForce& out) noexcept {
  const double vn = vc.dot(n);   // > 0: centres separating
  const double vsep = vn - growth;  // > 0: overlap shrinking (unloading)
  const double spring = law.k_n * overlap;
  double fn;
  if (law.damping == DampingModel::kHysteretic) {
    // Eq. 14 with the dissipating sign: |F_cn| (1 - gamma_n sgn(-dxi/dt)), never attractive.
    const double sgn = vsep > 0.0 ? 1.0 : (vsep < 0.0 ? -1.0 : 0.0);
    fn = spring * (1.0 - law.gamma_n * sgn);
  } else {
    fn = spring - law.eta_factor * std::sqrt(1.0 / inv_m_eff) * vsep;
  }
  // Tangential spring (Eqs. 15-16). The old history is turned into the current tangent plane
  // keeping its length (a rigid rotation of the pair must not shrink it), then the slip of
  // this step is added.
  const Vec3d vs = vc - vn * n;
  const double h_n = history.dot(n);
  if (h_n != 0.0) {
    const double len2 = history.squaredNorm();
    Vec3d proj = history - h_n * n;
    const double p2 = proj.squaredNorm();
    history = p2 > 0.0 ? Vec3d(proj * std::sqrt(len2 / p2)) : proj;
  }
  history += vs * law.dt;
  Vec3d ft = -law.k_s * history;
  const double cap = mu * std::fabs(fn);
  const double ft2 = ft.squaredNorm();
  if (ft2 > cap * cap) {
    // Coulomb cap and Cundall-Strack rescale: the spring is shortened to the sliding force.
    const double scale = cap / std::sqrt(ft2);
    ft *= scale;
    history *= scale;
  }
  out.force = fn * n + ft;
  out.n_cross_ft = n.cross(ft);
  out.overlap = overlap;
  out.normal_force = fn;
}

/// Sphere-sphere contact. d = x_i - (x_j + shift L) is the branch vector between the centres;
/// growth = dR_i/dt + dR_j/dt (0 outside the growing stage).
/// Returns false (and clears the history: the contact has opened) when they do not overlap.
inline bool pair_contact(const ContactLaw& law, const Vec3d& d, double r_i, double r_j,
                         const Vec3d& v_i, const Vec3d& v_j, const Vec3d& w_i, const Vec3d& w_j,
                         double inv_m_i, double inv_m_j, double mu, double growth,
                         Vec3d& history, ContactForce& out) noexcept {
  const double sum = r_i + r_j;
  const double d2 = d.squaredNorm();
  if (!(d2 < sum * sum)) {
    history.setZero();
    return false;
  }
  const double dist = std::sqrt(d2);
  // Coincident centres (possible only at the start of growth): any fixed normal will do.
  const Vec3d n = dist > 0.0 ? Vec3d(d / dist) : Vec3d(0.0, 0.0, 1.0);
  const Vec3d vc = (v_i - v_j) - (r_i * w_i + r_j * w_j).cross(n);
  contact_response(law, n, sum - dist, vc, inv_m_i + inv_m_j, mu, growth, history, out);
  return true;
}

/// Sphere-bottom wall contact (wall z = 0, infinite mass and radius, at rest): n = +z,
/// overlap R - z; growth = dR/dt. Returns false (and clears the history) when the sphere does
/// not touch it.
inline bool wall_contact(const ContactLaw& law, double z, double r, const Vec3d& v,
                         const Vec3d& w, double inv_m, double mu, double growth, Vec3d& history,
                         ContactForce& out) noexcept {
  if (!(z < r)) {
    history.setZero();
    return false;
  }
  const Vec3d n(0.0, 0.0, 1.0);
  const Vec3d vc = v - r * w.cross(n);
  contact_response(law, n, r - z, vc, inv_m, mu, growth, history, out);
  return true;
}

}  // namespace mgcd::dem
