#pragma once
// The coarse side of a single-insert level pair: each native of a coarse grid C scans the cells
// of the finer grid F that its box, grown by half F's cell, covers. The forward way (every finer
// object queries C, scan_slot_queries) costs a query, ~4 column reads and ~(1 + s/C)^3 coarse
// candidates per finer object; when the coarse objects are few (a binary mixture: 200 big
// spheres among 60,000 small ones) their covers hold far fewer windows and candidates in all.
//
// The same pairs with the same verdicts, bit for bit: each candidate is tested as the forward
// query tests it — the finer box first, the coarse box shifted by the image shift seen from the
// finer object (the negated shift of the finer cell's image seen from the coarse one) — and
// stored by the same put(). A box is under half a period, so one image of a pair at most
// overlaps, and each image of a finer cell is visited once. Internal to mgcd::core.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "grid/cell_grid.hpp"
#include "grid/grid_geometry.hpp"
#include "grid/overlap.hpp"
#include "grid/pair_sink.hpp"

namespace mgcd::detail {

// First slot of each column (x, y) of F (index x * ny + y), and the end: size nx * ny + 1.
inline void column_starts(const GridGeometry& gf, const CellGrid& F,
                          std::vector<std::uint32_t>& start) {
  const std::int64_t nx = gf.ax[0].n, ny = gf.ax[1].n;
  start.resize(static_cast<std::size_t>(nx * ny) + 1);
  const std::uint64_t* K = F.keys.data();
  const std::uint64_t* end = K + F.size();
  const std::uint64_t* p = K;
  for (std::int64_t x = 0; x < nx; ++x)
    for (std::int64_t y = 0; y < ny; ++y) {
      p = std::lower_bound(p, end, gf.column(x, y));
      start[static_cast<std::size_t>(x * ny + y)] = static_cast<std::uint32_t>(p - K);
    }
  start.back() = static_cast<std::uint32_t>(F.size());
}

// First index in [b, e) whose key is >= k (keys sorted), without branches on the keys.
inline std::uint32_t lower_key(const std::uint64_t* K, std::uint32_t b, std::uint32_t e,
                               std::uint64_t k) {
  std::uint32_t len = e - b;
  const std::uint64_t* base = K + b;
  while (len > 0) {
    const std::uint32_t half = len / 2;
    const bool right = base[half] < k;
    base += right ? half + 1 : 0;
    len = right ? len - half - 1 : half;
  }
  return static_cast<std::uint32_t>(base - K);
}

// Cell span [lo, hi] of one axis of F that a coarse box's wrapped extent [l, h], grown by
// reach, can reach: unwrapped coordinates on a periodic axis (images: lo may be negative, hi
// may pass n), clipped to the grid on an open one (empty when lo > hi).
inline void cover_span(const AxisCells& a, double l, double h, double reach, std::int64_t& lo,
                       std::int64_t& hi) {
  const double tl = (l - reach - a.origin) * a.inv_edge;
  const double th = (h + reach - a.origin) * a.inv_edge;
  if (a.periodic) {
    // A box is under half a period and the centre is wrapped: |t| < 2 n, in range.
    lo = floor_int(tl);
    hi = floor_int(th);
    return;
  }
  const double top = static_cast<double>(a.n - 1);
  const double cl = std::min(std::max(tl, 0.0), top + 1.0);
  const double ch = std::min(std::max(th, -1.0), top);
  lo = static_cast<std::int64_t>(cl);
  hi = ch < 0.0 ? -1 : static_cast<std::int64_t>(ch);
}

// Coarse slots [c0, c1) of C against the finer grid F (geometry gf, column starts `cols`).
template <bool Periodic>
void scan_covers(const GridGeometry& gf, const CellGrid& F, const std::uint32_t* cols,
                 const CellGrid& C, std::size_t c0, std::size_t c1, WorkerPairs& out) {
  const double reach = 0.5 * gf.cell_size;
  const double period[3] = {gf.ax[0].period, gf.ax[1].period, gf.ax[2].period};
  const std::uint64_t* K = F.keys.data();
  const Slot* fs = F.slot.data();
  const std::int64_t ny = gf.ax[1].n, nz = gf.ax[2].n;
  for (std::size_t c = c0; c < c1; ++c) {
    const Slot& cs = C.slot[c];
    std::int64_t lo[3], hi[3];
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      double l = cs.box.lo[k], h = cs.box.hi[k];
      if constexpr (Periodic) {
        if (gf.ax[k].periodic) {
          const double w = static_cast<double>(cs.wrap[k]) * gf.ax[k].period;
          l -= w;
          h -= w;
        }
      }
      cover_span(gf.ax[k], l, h, reach, lo[k], hi[k]);
      empty |= lo[k] > hi[k];
    }
    if (empty) continue;
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
      std::int64_t cx = x, sx = 0;
      if constexpr (Periodic) {
        sx = floor_div(x, gf.ax[0].n);
        cx = x - sx * gf.ax[0].n;
      }
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        std::int64_t cy = y, sy = 0;
        if constexpr (Periodic) {
          sy = floor_div(y, ny);
          cy = y - sy * ny;
        }
        const std::size_t col = static_cast<std::size_t>(cx * ny + cy);
        const std::uint32_t b0 = cols[col], b1 = cols[col + 1];
        if (b0 == b1) continue;
        const std::uint64_t base = gf.column(cx, cy);
        // Runs of z cells with one image shift (one run on an open axis).
        std::int64_t s_lo = 0, s_hi = 0;
        if constexpr (Periodic) {
          if (gf.ax[2].periodic) {
            s_lo = floor_div(lo[2], nz);
            s_hi = floor_div(hi[2], nz);
          }
        }
        for (std::int64_t sz = s_lo; sz <= s_hi; ++sz) {
          const std::int64_t z0 = std::max<std::int64_t>(lo[2] - sz * nz, 0);
          const std::int64_t z1 = std::min<std::int64_t>(hi[2] - sz * nz, nz - 1);
          const std::uint32_t e0 = lower_key(K, b0, b1, base + static_cast<std::uint64_t>(z0));
          const std::uint32_t e1 = lower_key(K, e0, b1, base + static_cast<std::uint64_t>(z1) + 1);
          if (e0 == e1) continue;
          out.reserve_more(e1 - e0);
          out.candidates += e1 - e0;
          // The image shift of the coarse box seen from the finer object: -(sx, sy, sz).
          const int s[3] = {static_cast<int>(-sx), static_cast<int>(-sy), static_cast<int>(-sz)};
          if (!F.wrapped()) {
            // One pair shift for the run: the coarse box's shifted faces are computed once, by
            // the expressions of overlap_shifted_flat (b.hi + off, b.lo + off).
            const int sh[3] = {s[0] - cs.wrap[0], s[1] - cs.wrap[1], s[2] - cs.wrap[2]};
            double blo[3], bhi[3];
            for (int k = 0; k < 3; ++k) {
              const double off = static_cast<double>(sh[k]) * period[k];
              blo[k] = cs.box.lo[k] + off;
              bhi[k] = cs.box.hi[k] + off;
            }
            for (std::uint32_t b = e0; b < e1; ++b) {
              const Slot& f = fs[b];
              const bool keep = (f.box.lo[0] <= bhi[0]) & (blo[0] <= f.box.hi[0]) &
                                (f.box.lo[1] <= bhi[1]) & (blo[1] <= f.box.hi[1]) &
                                (f.box.lo[2] <= bhi[2]) & (blo[2] <= f.box.hi[2]);
              out.put(keep, f.id, cs.id, sh);
            }
            continue;
          }
          for (std::uint32_t b = e0; b < e1; ++b) {
            const Slot& f = fs[b];
            const int sh[3] = {s[0] + f.wrap[0] - cs.wrap[0], s[1] + f.wrap[1] - cs.wrap[1],
                               s[2] + f.wrap[2] - cs.wrap[2]};
            if constexpr (Periodic)
              out.put(overlap_shifted_flat(f.box, cs.box, sh, period), f.id, cs.id, sh);
            else
              out.put_open(overlap_open_flat(f.box, cs.box), f.id, cs.id);
          }
        }
      }
    }
  }
}

}  // namespace mgcd::detail
