#include "mgcd/core/workloads.hpp"

#include <cmath>
#include <numeric>

namespace mgcd::workloads {

namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

double edge_for(const std::vector<double>& sides, double density) {
  double vol = 0.0;
  for (double s : sides) vol += s * s * s;
  return std::cbrt(vol / density);
}

void shuffle(std::vector<double>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng.next() % i);
    std::swap(v[i - 1], v[j]);
  }
}

Aabb cube(double cx, double cy, double cz, double s) {
  const double h = 0.5 * s;
  return Aabb{{cx - h, cy - h, cz - h}, {cx + h, cy + h, cz + h}};
}
}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& s : s_) s = splitmix(seed);
}

std::uint64_t Rng::next() noexcept {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

std::vector<double> monosize(std::size_t n, double side) { return std::vector<double>(n, side); }

std::vector<double> bimodal(std::size_t n_big, double w_big, std::size_t n_small, double w_small) {
  std::vector<double> v(n_big, w_big);
  v.insert(v.end(), n_small, w_small);
  return v;
}

std::vector<double> uniform_sizes(std::size_t n, double s_min, double s_max, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> v(n);
  for (auto& s : v) s = rng.uniform(s_min, s_max);
  return v;
}

std::vector<double> power_law(std::size_t n, double s_min, double s_max, double exponent,
                              std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> v(n);
  const double a = 1.0 - exponent;
  const double lo = std::pow(s_min, a), hi = std::pow(s_max, a);
  for (auto& s : v) s = std::min(s_max, std::max(s_min, std::pow(lo + (hi - lo) * rng.uniform(), 1.0 / a)));
  return v;
}

Workload scatter(std::vector<double> sides, double density, std::uint64_t seed,
                 std::array<bool, 3> periodic) {
  Rng rng(seed);
  shuffle(sides, rng);
  const double L = edge_for(sides, density);
  Workload w;
  w.domain = Domain{{0, 0, 0}, {L, L, L}, periodic};
  w.boxes.reserve(sides.size());
  for (double s : sides) {
    const double x = rng.uniform(0, L), y = rng.uniform(0, L), z = rng.uniform(0, L);
    w.boxes.push_back(cube(x, y, z, s));
  }
  return w;
}

Workload clustered(std::vector<double> sides, double density, std::size_t clusters, double spread,
                   std::uint64_t seed) {
  Rng rng(seed);
  shuffle(sides, rng);
  const double L = edge_for(sides, density);
  std::vector<Vec3> centres(clusters == 0 ? 1 : clusters);
  for (auto& c : centres) c = {rng.uniform(0, L), rng.uniform(0, L), rng.uniform(0, L)};
  Workload w;
  w.domain = Domain{{0, 0, 0}, {L, L, L}, {false, false, false}};
  for (double s : sides) {
    const Vec3& c = centres[rng.next() % centres.size()];
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      // Sum of three uniforms: a cheap bell shape.
      const double g = rng.uniform(-1, 1) + rng.uniform(-1, 1) + rng.uniform(-1, 1);
      p[k] = c[k] + g * spread * L;
    }
    w.boxes.push_back(cube(p[0], p[1], p[2], s));
  }
  return w;
}

}  // namespace mgcd::workloads
