#include "spheres.hpp"

#include <algorithm>
#include <cmath>

#include "mgcd/core/parallel.hpp"

namespace mgcd::python {

namespace {

constexpr std::size_t kSphereGrain = std::size_t{1} << 14;

}  // namespace

std::size_t sphere_boxes(const double* centers, const double* radii, std::size_t n,
                         std::vector<Aabb>& boxes) {
  boxes.resize(n);
  return par::reduce(
      0, n, kSphereGrain, n,
      [&](std::size_t b, std::size_t e, std::size_t first_bad) {
        for (std::size_t i = b; i < e; ++i) {
          const double* c = centers + 3 * i;
          const double r = radii[i];
          bool good = std::isfinite(r) && r >= 0.0;
          for (int k = 0; k < 3; ++k) {
            good = good && std::isfinite(c[k]);
            boxes[i].lo[k] = c[k] - r;
            boxes[i].hi[k] = c[k] + r;
          }
          if (!good) first_bad = std::min(first_bad, i);
        }
        return first_bad;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
}

TouchingSpheres::TouchingSpheres(const double* centers, const double* radii, const Domain& domain)
    : centers_(centers),
      radii_(radii),
      period_{domain.periodic[0] ? domain.period(0) : 0.0,
              domain.periodic[1] ? domain.period(1) : 0.0,
              domain.periodic[2] ? domain.period(2) : 0.0} {}

std::size_t TouchingSpheres::keep(std::span<Pair> pairs) const {
  std::size_t kept = 0;
  for (const Pair p : pairs) {
    const double* ci = centers_ + 3 * std::size_t{p.i};
    const double* cj = centers_ + 3 * std::size_t{p.j};
    const double dx = ci[0] - (cj[0] + p.shift[0] * period_[0]);
    const double dy = ci[1] - (cj[1] + p.shift[1] * period_[1]);
    const double dz = ci[2] - (cj[2] + p.shift[2] * period_[2]);
    const double reach = radii_[p.i] + radii_[p.j];
    pairs[kept] = p;
    kept += dx * dx + dy * dy + dz * dz <= reach * reach ? 1 : 0;
  }
  return kept;
}

}  // namespace mgcd::python
