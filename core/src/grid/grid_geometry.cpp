#include "grid/grid_geometry.hpp"

#include <algorithm>
#include <limits>

#include "mgcd/core/radix_sort.hpp"

namespace mgcd::detail {

double cell_size_for(double s_max, double max_abs, double extent) noexcept {
  double c = s_max * (1.0 + 1e-9) + max_abs * 1e-12;
  // Points only: any positive edge is correct; take one that keeps the cell count modest.
  if (!(c > 0.0)) c = extent > 0.0 ? extent * 0x1p-20 : 1.0;
  if (!(c > 0.0)) c = std::numeric_limits<double>::min();
  return c;
}

namespace {
// Bits of an axis' key field. An open y or z axis keeps one value beyond its cells (-1 and n
// then fall into no member's cell: the half-stencil scans need no clipping at those faces).
int field_bits(const AxisCells& a, int k) {
  const auto n = static_cast<std::uint64_t>(a.n);
  return bits_for(k > 0 && !a.periodic ? n + 1 : n);
}
}  // namespace

GridGeometry make_geometry(double cell, const Vec3& cmin, const Vec3& cmax, const Domain& d) {
  GridGeometry g;
  constexpr double kMaxCells = 0x1p61;
  for (;;) {
    int bits = 0;
    for (int k = 0; k < 3; ++k) {
      AxisCells& a = g.ax[k];
      a.periodic = d.periodic[k];
      if (a.periodic) {
        a.period = d.period(k);
        a.origin = d.lo[k];
        const double n = std::max(1.0, std::floor(a.period / cell));
        a.n = n > kMaxCells ? static_cast<std::int64_t>(kMaxCells) : static_cast<std::int64_t>(n);
        a.edge = a.period / static_cast<double>(a.n);
      } else {
        a.origin = cmin[k];
        const double n = std::floor((cmax[k] - cmin[k]) / cell) + 1.0;
        a.n = n > kMaxCells ? static_cast<std::int64_t>(kMaxCells) : static_cast<std::int64_t>(n);
        a.edge = cell;
      }
      a.inv_edge = 1.0 / a.edge;
      bits += field_bits(a, k);
    }
    if (bits <= 62) break;
    cell *= 2.0;
  }
  g.cell_size = cell;
  g.bits_y = field_bits(g.ax[1], 1);
  g.bits_z = field_bits(g.ax[2], 2);
  g.key_bits = field_bits(g.ax[0], 0) + g.bits_y + g.bits_z;
  return g;
}

}  // namespace mgcd::detail
