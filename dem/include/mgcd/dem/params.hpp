#pragma once
/// The settings of a DEM run (STYLE habit 11): plain struct, SI units on every field, defaults
/// from the paper's Table I and Sec. IV.B where it gives them, validated once by validate().

#include <cstdint>
#include <string>

namespace mgcd::dem {

/// Normal damping law.
enum class DampingModel : std::uint8_t {
  /// The paper's Eq. 14, with the sign that dissipates (docs/architecture.md "Physics: Eq. 14's
  /// sign"): total normal force
  /// (1 + gamma_n) k_n xi_n while approaching, (1 - gamma_n) k_n xi_n while separating. Never
  /// attractive. Head-on restitution e = sqrt((1 - gamma_n) / (1 + gamma_n)), independent of
  /// mass and stiffness.
  kHysteretic,
  /// Linear viscous dashpot F = -eta v_n n, what LIGGGHTS (hooke/stiffness) and LAMMPS
  /// (gran/hooke/history, granular hooke + damping tsuji) run. eta = 2 zeta sqrt(m_eff k_n) with
  /// zeta = -ln e / sqrt(pi^2 + ln^2 e), so every pair, whatever its masses, and every
  /// particle-wall contact (m_eff = m) has head-on restitution e (measured where the overlap
  /// returns to zero; the dashpot may pull slightly at the end of a contact, as in the peers).
  kLinearDashpot,
};

struct DemParams {
  // --- contact model (paper Table I) ---
  double k_n = 1.0e7;  ///< Normal spring stiffness (N/m), > 0.
  double k_s = 1.0e7;  ///< Tangential spring stiffness (N/m), >= 0.
  DampingModel damping = DampingModel::kHysteretic;
  double gamma_n = 0.7;       ///< Hysteretic damping constant (1), in [0, 1). kHysteretic only.
  double restitution = 0.3;   ///< Head-on restitution e (1), in (0, 1]. kLinearDashpot only.
  /// Coulomb friction particle-particle (1), >= 0. The paper's Table I lost its value; only
  /// mu_pp ~ 0 reaches the paper's 0.636 in this protocol, so that is the default
  /// (docs/architecture.md "Physics: the missing mu").
  double mu_pp = 0.0;
  double mu_wall = 0.5;  ///< Coulomb friction particle-bottom wall (1), >= 0.

  // --- material and field ---
  double density = 7800.0;  ///< Particle density rho (kg/m^3), > 0. m = rho 4/3 pi R^3.
  double gravity = 9.8;     ///< Gravitational acceleration (m/s^2), >= 0, along -z.

  // --- time stepping and protocol (paper Sec. IV.B) ---
  double dt = 1.0e-5;  ///< Time step (s), > 0.
  /// Verlet skin (m), > 0: candidate pairs are those within R_i + R_j + skin; the list is
  /// rebuilt when the two largest displacements plus radius growths since the last build sum
  /// to more than the skin (SimulationOptions::rebuild_test).
  double skin = 0.005;
  /// Steps of the growing stage (radii ramp linearly 0 -> target, gravity off). 0: no growing
  /// stage (the run starts at the target radii with gravity on, e.g. from a peer's state).
  std::uint64_t growing_steps = 20000;
  std::uint64_t total_steps = 300000;  ///< Steps of the whole run, growing included (>= growing).
  /// Settled criterion: the run ends early when the kinetic energy per particle (J) falls below
  /// this, in the settling stage, after settle_min_steps steps of settling. 0: off.
  double settled_ke_per_particle = 0.0;
  std::uint64_t settle_min_steps = 1000;  ///< Settling steps before the criterion may end a run.

  // --- stability guard: a run stops with an error, never goes on silently ---
  double max_speed = 100.0;  ///< A particle faster than this (m/s), or a NaN, stops the run.
  /// An overlap larger than this fraction of the smaller TARGET radius of a contact stops the run.
  double max_overlap_ratio = 0.2;
};

/// Returns "" when every field is in range, else one line naming the first bad field, its value
/// and the allowed range ("DemParams.k_n = -1: must be finite and > 0").
[[nodiscard]] std::string validate(const DemParams& p);

/// zeta of a linear spring-dashpot with restitution e: -ln e / sqrt(pi^2 + ln^2 e) (0 for e = 1).
[[nodiscard]] double dashpot_zeta(double restitution) noexcept;

/// Restitution of a head-on collision under the hysteretic law: sqrt((1 - g) / (1 + g)).
[[nodiscard]] double hysteretic_restitution(double gamma_n) noexcept;

/// Contact duration of a linear spring pair, t_c = pi sqrt(m_eff / k_n) (s).
[[nodiscard]] double contact_time(double m_eff, double k_n) noexcept;

/// Sphere mass rho 4/3 pi R^3 (kg).
[[nodiscard]] double sphere_mass(double density, double radius) noexcept;

}  // namespace mgcd::dem
