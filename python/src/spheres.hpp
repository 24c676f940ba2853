#pragma once
// Sphere contacts from the box broad phase: the spheres' bounding boxes, then the exact
// sphere-sphere test on each overlapping pair (closed: touching spheres are in contact, as
// touching boxes overlap), run by the detector before it sorts its pairs. Everything here runs
// without the GIL; the kept pairs come out in the detector's (i, j) order for any thread count.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"
#include "mgcd/core/pair_filter.hpp"

namespace mgcd::python {

/// Buffers kept by a detector between calls (no allocation when warm).
struct SphereScratch {
  std::vector<Aabb> boxes;
};

/// Fills `boxes` with [c - r, c + r] per sphere (centres as (n, 3) rows). Returns the first index
/// whose centre is not finite or whose radius is not finite and >= 0, or n when all are good.
[[nodiscard]] std::size_t sphere_boxes(const double* centers, const double* radii, std::size_t n,
                                       std::vector<Aabb>& boxes);

/// The exact test as the detector's narrow phase (Detector::detect_filtered): a box pair is kept
/// when its spheres touch, |x_i - (x_j + shift L)| <= r_i + r_j. The arrays must outlive the call.
class TouchingSpheres final : public PairFilter {
 public:
  TouchingSpheres(const double* centers, const double* radii, const Domain& domain);
  [[nodiscard]] std::size_t keep(std::span<Pair> pairs) const override;

 private:
  const double* centers_;
  const double* radii_;
  double period_[3];
};

}  // namespace mgcd::python
