#include "mgcd/dem/params.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace mgcd::dem {

namespace {

std::string bad(const char* field, double value, const char* rule) {
  std::ostringstream s;
  s.precision(17);
  s << "DemParams." << field << " = " << value << ": " << rule;
  return s.str();
}

}  // namespace

std::string validate(const DemParams& p) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  auto non_negative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!positive(p.k_n)) return bad("k_n", p.k_n, "must be finite and > 0 (N/m)");
  if (!non_negative(p.k_s)) return bad("k_s", p.k_s, "must be finite and >= 0 (N/m)");
  if (p.damping == DampingModel::kHysteretic) {
    if (!(std::isfinite(p.gamma_n) && p.gamma_n >= 0.0 && p.gamma_n < 1.0))
      return bad("gamma_n", p.gamma_n,
                 "must be in [0, 1) (>= 1 would make the separating force attractive)");
  } else if (p.damping == DampingModel::kLinearDashpot) {
    if (!(std::isfinite(p.restitution) && p.restitution > 0.0 && p.restitution <= 1.0))
      return bad("restitution", p.restitution, "must be in (0, 1]");
  } else {
    return bad("damping", static_cast<double>(p.damping), "unknown damping model");
  }
  if (!non_negative(p.mu_pp)) return bad("mu_pp", p.mu_pp, "must be finite and >= 0");
  if (!non_negative(p.mu_wall)) return bad("mu_wall", p.mu_wall, "must be finite and >= 0");
  if (!positive(p.density)) return bad("density", p.density, "must be finite and > 0 (kg/m^3)");
  if (!non_negative(p.gravity)) return bad("gravity", p.gravity, "must be finite and >= 0 (m/s^2)");
  if (!positive(p.dt)) return bad("dt", p.dt, "must be finite and > 0 (s)");
  if (!positive(p.skin)) return bad("skin", p.skin, "must be finite and > 0 (m)");
  if (p.total_steps < p.growing_steps)
    return bad("total_steps", static_cast<double>(p.total_steps),
               "must be >= growing_steps (the growing stage is part of the run)");
  if (!non_negative(p.settled_ke_per_particle))
    return bad("settled_ke_per_particle", p.settled_ke_per_particle,
               "must be finite and >= 0 (J; 0 turns the criterion off)");
  if (!positive(p.max_speed)) return bad("max_speed", p.max_speed, "must be finite and > 0 (m/s)");
  if (!positive(p.max_overlap_ratio))
    return bad("max_overlap_ratio", p.max_overlap_ratio, "must be finite and > 0");
  return {};
}

double dashpot_zeta(double restitution) noexcept {
  if (restitution >= 1.0) return 0.0;
  const double l = std::log(restitution);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double hysteretic_restitution(double gamma_n) noexcept {
  return std::sqrt((1.0 - gamma_n) / (1.0 + gamma_n));
}

double contact_time(double m_eff, double k_n) noexcept {
  return std::numbers::pi * std::sqrt(m_eff / k_n);
}

double sphere_mass(double density, double radius) noexcept {
  return density * (4.0 / 3.0) * std::numbers::pi * radius * radius * radius;
}

}  // namespace mgcd::dem
