#pragma once
/// Axis-aligned boxes and the small vector type of the contact-detection core.
/// Plain value types: no particles, no files (core knows neither).

#include <array>
#include <cstddef>

namespace mgcd {

using Vec3 = std::array<double, 3>;

/// A closed axis-aligned bounding box [lo, hi] (unit: whatever length unit the caller uses).
/// Boxes that touch (lo of one == hi of the other) overlap.
struct Aabb {
  Vec3 lo{0.0, 0.0, 0.0};
  Vec3 hi{0.0, 0.0, 0.0};
};
static_assert(sizeof(Aabb) == 48, "Aabb is read in bulk from (N, 6) float64 arrays");

/// Longest side s_i of the box (paper Sec. II): what decides the grid level of an object.
[[nodiscard]] constexpr double longest_side(const Aabb& b) noexcept {
  const double x = b.hi[0] - b.lo[0], y = b.hi[1] - b.lo[1], z = b.hi[2] - b.lo[2];
  return x > y ? (x > z ? x : z) : (y > z ? y : z);
}

[[nodiscard]] constexpr double center(const Aabb& b, int axis) noexcept {
  return 0.5 * (b.lo[axis] + b.hi[axis]);
}

}  // namespace mgcd
