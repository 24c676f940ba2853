#pragma once
// One grid level's geometry: cell edges, counts and keys, and how a box centre maps to a cell.
// Internal to mgcd::core.

#include <array>
#include <cmath>
#include <cstdint>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"

namespace mgcd::detail {

struct AxisCells {
  std::int64_t n = 1;       // cells along the axis
  double origin = 0.0;      // lower face of cell 0
  double edge = 1.0;        // cell edge
  double inv_edge = 1.0;
  double period = 0.0;      // > 0 on periodic axes
  bool periodic = false;
};

// floor(t) as an integer for |t| < 2^62, without a libm call (x86-64's baseline has no
// rounding instruction, and std::floor is a function call there).
[[nodiscard]] inline std::int64_t floor_int(double t) noexcept {
  const auto c = static_cast<std::int64_t>(t);
  return c - static_cast<std::int64_t>(t < static_cast<double>(c));
}

// Integer floor division and modulo for a possibly negative cell coordinate.
[[nodiscard]] inline std::int64_t floor_div(std::int64_t a, std::int64_t n) noexcept {
  const std::int64_t q = a / n;
  return (a % n != 0 && (a < 0) != (n < 0)) ? q - 1 : q;
}

// Cell keys are bit fields x | y | z (z lowest), each field wide enough for its axis, so that
// a column (x, y) is one contiguous key range and decoding is shifts, not divisions. The y and
// z fields of open axes hold one value more than the axis has cells: the keys of the cells -1
// and n beside a face (as unsigned key arithmetic forms them) belong to no member.
struct GridGeometry {
  std::array<AxisCells, 3> ax{};
  double cell_size = 0.0;   // requested edge (the largest native side, with margin)
  int bits_y = 1, bits_z = 1;
  int key_bits = 3;         // bits of the largest key

  [[nodiscard]] std::uint64_t column(std::int64_t x, std::int64_t y) const noexcept {
    return (static_cast<std::uint64_t>(x) << (bits_y + bits_z)) |
           (static_cast<std::uint64_t>(y) << bits_z);
  }
  [[nodiscard]] std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) const noexcept {
    return column(x, y) | static_cast<std::uint64_t>(z);
  }
  void decode(std::uint64_t k, std::int64_t& x, std::int64_t& y, std::int64_t& z) const noexcept {
    z = static_cast<std::int64_t>(k & ((std::uint64_t{1} << bits_z) - 1));
    y = static_cast<std::int64_t>((k >> bits_z) & ((std::uint64_t{1} << bits_y) - 1));
    x = static_cast<std::int64_t>(k >> (bits_y + bits_z));
  }
  // Cells of the grid, and the dense (row-major, z fastest) index of a cell: same order as keys.
  [[nodiscard]] double cell_count() const noexcept {
    return static_cast<double>(ax[0].n) * static_cast<double>(ax[1].n) *
           static_cast<double>(ax[2].n);
  }
  [[nodiscard]] std::uint64_t dense(std::int64_t x, std::int64_t y, std::int64_t z) const noexcept {
    return (static_cast<std::uint64_t>(x) * static_cast<std::uint64_t>(ax[1].n) +
            static_cast<std::uint64_t>(y)) *
               static_cast<std::uint64_t>(ax[2].n) +
           static_cast<std::uint64_t>(z);
  }
  // Largest z key offset of a column.
  [[nodiscard]] std::uint64_t z_max() const noexcept {
    return static_cast<std::uint64_t>(ax[2].n - 1);
  }
  [[nodiscard]] Vec3 edges() const noexcept { return {ax[0].edge, ax[1].edge, ax[2].edge}; }

  // Position relative to the grid in the wrapped frame: on a periodic axis the centre is moved
  // by whole periods into [origin, origin + period); `wrap` receives the number of periods.
  [[nodiscard]] double wrapped(int k, double x, int& wrap) const noexcept {
    const AxisCells& a = ax[k];
    if (!a.periodic) {
      wrap = 0;
      return x;
    }
    // Validation bounds |wrap| by kMaxWrap, so the floor is in range.
    const std::int64_t w = floor_int((x - a.origin) / a.period);
    wrap = static_cast<int>(w);
    return x - static_cast<double>(w) * a.period;
  }
  // Cell coordinate of a wrapped position, not clamped (may lie outside [0, n)).
  [[nodiscard]] std::int64_t coord(int k, double xw) const noexcept {
    const double t = (xw - ax[k].origin) * ax[k].inv_edge;
    // Far outside the grid: saturate (callers only compare against [-1, n]).
    if (!(t >= -2.0)) return -2;
    if (t > static_cast<double>(ax[k].n) + 1.0) return ax[k].n + 1;
    return floor_int(t);
  }
  // Cell coordinate of a member's wrapped centre, clamped into [0, n) against rounding.
  [[nodiscard]] std::int64_t member_coord(int k, double xw) const noexcept {
    const std::int64_t c = coord(k, xw);
    return c < 0 ? 0 : (c >= ax[k].n ? ax[k].n - 1 : c);
  }
};

// Geometry for cells of edge >= cell over centres in [cmin, cmax] (open axes; periodic axes
// use the domain). The edge is doubled until the key space fits in 62 bits, so a huge sparse
// domain costs a coarser grid, never memory proportional to the domain.
[[nodiscard]] GridGeometry make_geometry(double cell, const Vec3& cmin, const Vec3& cmax,
                                         const Domain& domain);

// Cell edge for a level whose largest native side is s_max: strictly larger than s_max, with a
// margin that absorbs the rounding of centres and cell coordinates at coordinates up to
// max_abs; positive even when every native box is a point (extent: of the centres).
[[nodiscard]] double cell_size_for(double s_max, double max_abs, double extent) noexcept;

// Images of the cell coordinates clo..chi along an axis: the cell each maps to and the periodic
// shift of that image (in periods). Open axes drop coordinates outside [0, n).
struct AxisImage {
  std::int64_t c;
  int shift;
  int slot;  // clo + slot == the unwrapped coordinate
};
inline int axis_images(const AxisCells& a, std::int64_t clo, std::int64_t chi, AxisImage* out) {
  int m = 0;
  for (std::int64_t c = clo; c <= chi; ++c) {
    if (a.periodic) {
      const std::int64_t s = floor_div(c, a.n);
      out[m++] = AxisImage{c - s * a.n, static_cast<int>(s), static_cast<int>(c - clo)};
    } else if (c >= 0 && c < a.n) {
      out[m++] = AxisImage{c, 0, static_cast<int>(c - clo)};
    }
  }
  return m;
}

}  // namespace mgcd::detail
