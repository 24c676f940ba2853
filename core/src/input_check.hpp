#pragma once
// The pieces of validate_input(), so that a detector can check its boxes inside a pass it makes
// anyway (the level assignment's size and centre pass) instead of a pass of their own.
// Internal to mgcd::core.

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"
#include "mgcd/core/status.hpp"
#include "mgcd/core/validate.hpp"

namespace mgcd::detail {

// The domain and count checks of validate_input() (no per-box pass).
[[nodiscard]] Status validate_domain(std::span<const Aabb> boxes, const Domain& d);

// The error validate_input() reports for boxes[bad], the lowest bad index.
[[nodiscard]] Status describe_bad_box(std::span<const Aabb> boxes, const Domain& d,
                                      std::size_t bad);

// Is a box valid? Comparisons only (NaN fails them all, and so do infinities and coordinates
// beyond kMaxCoordinate); the periodic checks only where an axis is periodic.
class BoxCheck {
 public:
  explicit BoxCheck(const Domain& d) : d_(d), any_periodic_(d.any_periodic()) {
    for (int k = 0; k < 3; ++k) half_[k] = 0.5 * d.period(k);
  }
  [[nodiscard]] bool operator()(const Aabb& b) const {
    constexpr double kMax = kMaxCoordinate;
    bool ok = true;
    for (int k = 0; k < 3; ++k)
      ok &= (b.lo[k] >= -kMax) & (b.hi[k] <= kMax) & (b.lo[k] <= b.hi[k]);
    if (ok && any_periodic_) {
      for (int k = 0; k < 3; ++k) {
        if (!d_.periodic[k]) continue;
        // |floor(t)| <= kMaxWrap, as validate_input() checks it, without the libm floor call:
        // floor(t) >= -K iff t >= -K, and floor(t) <= K iff t < K + 1 (K an integer).
        const double t = (center(b, k) - d_.lo[k]) / d_.period(k);
        ok &= (b.hi[k] - b.lo[k] < half_[k]) & (t >= -double{kMaxWrap}) &
              (t < double{kMaxWrap} + 1.0);
      }
    }
    return ok;
  }

 private:
  const Domain& d_;
  double half_[3];
  bool any_periodic_;
};

}  // namespace mgcd::detail
