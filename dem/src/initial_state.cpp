#include "mgcd/dem/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "mgcd/core/workloads.hpp"

namespace mgcd::dem {

namespace {

bool finite(const Vec3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

std::string validate(const InitialState& s, double skin) {
  std::ostringstream e;
  e.precision(17);
  const std::size_t n = s.position.size();
  auto sized = [&](std::size_t m, const char* name) {
    if (m != 0 && m != n) e << "InitialState." << name << " has " << m << " entries, position " << n;
    return m == 0 || m == n;
  };
  if (s.radius.size() != n) {
    e << "InitialState.radius has " << s.radius.size() << " entries, position " << n;
    return e.str();
  }
  if (!sized(s.velocity.size(), "velocity") || !sized(s.omega.size(), "omega") ||
      !sized(s.species.size(), "species") || !sized(s.id.size(), "id"))
    return e.str();
  if (n > 0xFFFFFFFEu) return "InitialState: more than 2^32 - 2 particles";
  const PackingBox& b = s.box;
  for (const auto& [name, v] : {std::pair{"lx", b.lx}, {"ly", b.ly}, {"height", b.height}}) {
    if (!(std::isfinite(v) && v > 0.0)) {
      e << "InitialState.box." << name << " = " << v << ": must be finite and > 0 (m)";
      return e.str();
    }
  }
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(s.position[i]) || (!s.velocity.empty() && !finite(s.velocity[i])) ||
        (!s.omega.empty() && !finite(s.omega[i]))) {
      e << "InitialState: particle " << i << " has a non-finite position, velocity or omega";
      return e.str();
    }
    if (!(std::isfinite(s.radius[i]) && s.radius[i] > 0.0)) {
      e << "InitialState.radius[" << i << "] = " << s.radius[i] << ": must be finite and > 0";
      return e.str();
    }
    r_max = std::max(r_max, s.radius[i]);
  }
  const double need = 4.0 * (r_max + 0.5 * skin);
  if (!(std::min(b.lx, b.ly) > need)) {
    e << "InitialState.box: lx = " << b.lx << ", ly = " << b.ly << " must exceed 4 (R_max + skin/2) = "
      << need << " m (minimum-image pairs across the periodic sides)";
    return e.str();
  }
  return {};
}

PackingBox paper_box(std::span<const double> radii, double volume_factor, double aspect) {
  double vol = 0.0;
  for (double r : radii) vol += (4.0 / 3.0) * std::numbers::pi * r * r * r;
  // volume_factor * vol = L * L * (aspect * L).
  const double l = std::cbrt(volume_factor * vol / aspect);
  return PackingBox{l, l, aspect * l};
}

InitialState make_growing_state(std::vector<double> radii, std::uint64_t seed,
                                std::vector<std::uint32_t> species) {
  InitialState s;
  s.box = paper_box(radii);
  const std::size_t n = radii.size();
  s.position.resize(n);
  workloads::Rng rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = radii[i];
    const double x = rng.uniform(0.0, s.box.lx);
    const double y = rng.uniform(0.0, s.box.ly);
    const double z = rng.uniform(std::min(r, 0.5 * s.box.height), std::max(s.box.height - r, 0.5 * s.box.height));
    s.position[i] = Vec3d(x, y, z);
  }
  s.radius = std::move(radii);
  s.species = std::move(species);
  return s;
}

std::vector<double> binary_radii(std::size_t n_big, double r_big, std::size_t n_small,
                                 double r_small) {
  std::vector<double> r(n_big, r_big);
  r.insert(r.end(), n_small, r_small);
  return r;
}

std::vector<std::uint32_t> binary_species(std::size_t n_big, std::size_t n_small) {
  std::vector<std::uint32_t> s(n_big, 0u);
  s.insert(s.end(), n_small, 1u);
  return s;
}

}  // namespace mgcd::dem
