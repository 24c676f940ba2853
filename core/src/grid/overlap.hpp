#pragma once
// The one box-box test of the library. Every detector, the brute-force oracle included, calls
// this with the same expressions, so that touching boxes (closed intervals) are decided the
// same way bit for bit. Internal to mgcd::core.

#include <array>
#include <cstdint>

#include "mgcd/core/geometry.hpp"

namespace mgcd::detail {

[[nodiscard]] inline bool overlap_open(const Aabb& a, const Aabb& b) noexcept {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

// On one axis, does [blo, bhi] translated by off overlap [alo, ahi]? Decided as
// a.lo - b.hi <= off and b.lo - a.hi <= -off: swapping the roles (a <-> b, off <-> -off) swaps
// the two conditions, so a scan that meets the pair as (b, a) decides a touch that lies within
// a rounding of the translated face as the oracle's (a, b) does. (b.hi + off <= ... rounds the
// translated face itself, and the two orders disagreed: the fuzz target detect found 24 pairs
// touching across a periodic seam that the oracle listed and the multigrid did not.) With
// off = 0 it is a.lo <= b.hi and b.lo <= a.hi exactly: the sign of a difference is exact.
[[nodiscard]] inline bool axis_overlap(double alo, double ahi, double blo, double bhi,
                                       double off) noexcept {
  return (alo - bhi <= off) & (blo - ahi <= -off);
}

// Does b translated by shift * period overlap a? (period is 0 on open axes, shift 0 there.)
[[nodiscard]] inline bool overlap_shifted(const Aabb& a, const Aabb& b, const int* shift,
                                          const double* period) noexcept {
  for (int k = 0; k < 3; ++k) {
    const double off = static_cast<double>(shift[k]) * period[k];
    if (!axis_overlap(a.lo[k], a.hi[k], b.lo[k], b.hi[k], off)) return false;
  }
  return true;
}

// The same verdicts from the same expressions, without short-circuit branches: for the scans'
// candidate loops, where the outcome is unpredictable and a taken-or-not branch mispredicts.
[[nodiscard]] inline bool overlap_open_flat(const Aabb& a, const Aabb& b) noexcept {
  return (a.lo[0] <= b.hi[0]) & (b.lo[0] <= a.hi[0]) & (a.lo[1] <= b.hi[1]) & (b.lo[1] <= a.hi[1]) &
         (a.lo[2] <= b.hi[2]) & (b.lo[2] <= a.hi[2]);
}
[[nodiscard]] inline bool overlap_shifted_flat(const Aabb& a, const Aabb& b, const int* shift,
                                               const double* period) noexcept {
  bool ok = true;
  for (int k = 0; k < 3; ++k) {
    const double off = static_cast<double>(shift[k]) * period[k];
    ok &= axis_overlap(a.lo[k], a.hi[k], b.lo[k], b.hi[k], off);
  }
  return ok;
}

}  // namespace mgcd::detail
