#pragma once
/// The Morton key the particle renumbering sorts by (reorder every `reorder_every` builds):
/// x and y taken periodically over the box, z over [z_lo, z_lo + z_extent] (the lowest and
/// highest centre), 10 bits per axis. One definition for the one-process renumbering and the
/// distributed one (mgcd::dist), so that both give every particle the same key bit for bit.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

inline constexpr int kMortonBits = 10;  ///< Per axis: 2^10 cells along each side of the box.

namespace detail {
/// Spreads the low 10 bits of v so that two zeros separate consecutive bits.
[[nodiscard]] constexpr std::uint64_t spread3(std::uint64_t v) noexcept {
  v &= 0x3FF;
  v = (v | (v << 16)) & 0x30000FF;
  v = (v | (v << 8)) & 0x300F00F;
  v = (v | (v << 4)) & 0x30C30C3;
  v = (v | (v << 2)) & 0x9249249;
  return v;
}
/// The cell of u along one axis, clamped to [0, 2^kMortonBits - 1]. A coordinate that gives no
/// number (a centre or extent at the edge of the doubles: inf - inf, inf / inf) goes to cell 0:
/// the key only orders the particles, and converting NaN to an integer is undefined.
[[nodiscard]] inline std::uint64_t morton_cell(double u, double lo, double extent) noexcept {
  constexpr double kTop = static_cast<double>((1 << kMortonBits) - 1);
  const double c = std::floor((u - lo) / extent * static_cast<double>(1 << kMortonBits));
  if (!(c > 0.0)) return 0;  // also NaN
  return static_cast<std::uint64_t>(std::min(c, kTop));
}
}  // namespace detail

/// z_extent: max(highest - lowest centre, 1e-12). The key has 3 * kMortonBits bits.
[[nodiscard]] inline std::uint64_t morton_key(const Vec3d& x, const PackingBox& box, double z_lo,
                                              double z_extent) noexcept {
  const double wx = x.x() - box.lx * std::floor(x.x() / box.lx);
  const double wy = x.y() - box.ly * std::floor(x.y() / box.ly);
  return detail::spread3(detail::morton_cell(wx, 0.0, box.lx)) |
         (detail::spread3(detail::morton_cell(wy, 0.0, box.ly)) << 1) |
         (detail::spread3(detail::morton_cell(x.z(), z_lo, z_extent)) << 2);
}

/// The z extent morton_key takes from the lowest and highest centre.
[[nodiscard]] inline double morton_z_extent(double z_lo, double z_hi) noexcept {
  return std::max(z_hi - z_lo, 1e-12);
}

}  // namespace mgcd::dem
