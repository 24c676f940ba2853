#pragma once
/// The space the boxes live in: bounds, and per axis open or periodic.

#include <algorithm>
#include <array>
#include <span>

#include "mgcd/core/geometry.hpp"

namespace mgcd {

/// On a periodic axis k the space is the circle [lo[k], hi[k]) of period hi[k] - lo[k]: a box is
/// equal to its copies shifted by whole periods, and a pair overlaps when its minimum images do.
/// Box centres may lie outside [lo, hi) on a periodic axis (they are wrapped), as long as the
/// resulting image shift fits in an int8 (|shift| <= 127 periods).
/// On an open axis the bounds are informational only: boxes may lie anywhere.
struct Domain {
  Vec3 lo{0.0, 0.0, 0.0};
  Vec3 hi{0.0, 0.0, 0.0};
  std::array<bool, 3> periodic{false, false, false};

  [[nodiscard]] double period(int axis) const noexcept { return hi[axis] - lo[axis]; }
  [[nodiscard]] bool any_periodic() const noexcept {
    return periodic[0] || periodic[1] || periodic[2];
  }
  /// A domain with every axis open: the bounds do not matter.
  [[nodiscard]] static Domain open() noexcept { return Domain{}; }
  /// The boxes' bounding box, every axis open (all zero for no boxes): the default domain of
  /// mgcd-detect and of the Python module.
  [[nodiscard]] static Domain bounding(std::span<const Aabb> boxes) noexcept {
    Domain d;
    if (boxes.empty()) return d;
    d.lo = boxes.front().lo;
    d.hi = boxes.front().hi;
    for (const Aabb& b : boxes)
      for (int k = 0; k < 3; ++k) {
        d.lo[k] = std::min(d.lo[k], b.lo[k]);
        d.hi[k] = std::max(d.hi[k], b.hi[k]);
      }
    return d;
  }
};

}  // namespace mgcd
