#pragma once
// Sphere contacts from the box broad phase: the spheres' bounding boxes, then the exact
// sphere-sphere test on each overlapping pair (closed: touching spheres are in contact, as
// touching boxes overlap). Everything here runs without the GIL and in parallel over fixed
// blocks, so the kept pairs come out in the detector's (i, j) order for any thread count.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"

namespace mgcd::python {

/// Buffers kept by a detector between calls (no allocation when warm).
struct SphereScratch {
  std::vector<Aabb> boxes;
  std::vector<std::uint8_t> touching;    ///< Per broad-phase pair: 1 when the spheres touch.
  std::vector<std::size_t> block_start;  ///< Per block of pairs: where its kept pairs go.
};

/// Fills `boxes` with [c - r, c + r] per sphere (centres as (n, 3) rows). Returns the first index
/// whose centre is not finite or whose radius is not finite and >= 0, or n when all are good.
[[nodiscard]] std::size_t sphere_boxes(const double* centers, const double* radii, std::size_t n,
                                       std::vector<Aabb>& boxes);

/// Marks the pairs whose spheres touch, |x_i - (x_j + shift L)| <= r_i + r_j, and returns how
/// many do.
[[nodiscard]] std::size_t mark_touching(std::span<const Pair> pairs, const double* centers,
                                        const double* radii, const Domain& domain,
                                        SphereScratch& scratch);

/// Writes the marked pairs, in order, as (i, j) int64 rows (and int8 shift rows when `shifts`).
void write_touching(std::span<const Pair> pairs, const SphereScratch& scratch, std::int64_t* ij,
                    std::int8_t* shifts);

}  // namespace mgcd::python
