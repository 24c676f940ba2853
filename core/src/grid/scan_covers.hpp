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

// First slot of every cell of F (dense row-major index, GridGeometry::dense), and the end:
// size cell_count + 1 (slots are in key order, which is the dense order).
inline void cell_starts(const GridGeometry& gf, const CellGrid& F,
                        HugeVector<std::uint32_t>& start) {
  slot_starts(
      gf, F, static_cast<std::size_t>(gf.cell_count()),
      [&gf](std::int64_t x, std::int64_t y, std::int64_t z) { return gf.dense(x, y, z); }, start);
}

// First slot of each column (x, y) of F (index x * ny + y), and the end: size nx * ny + 1. For
// a finer grid too sparse for a table of every cell.
inline void column_starts(const GridGeometry& gf, const CellGrid& F,
                          HugeVector<std::uint32_t>& start) {
  const std::int64_t ny = gf.ax[1].n;
  slot_starts(
      gf, F, static_cast<std::size_t>(gf.ax[0].n * ny),
      [ny](std::int64_t x, std::int64_t y, std::int64_t) { return x * ny + y; }, start);
}

// First index in [b, e) whose key is >= k (keys sorted), the halving without a branch.
inline std::uint32_t lower_key(const std::uint64_t* K, std::uint32_t b, std::uint32_t e,
                               std::uint64_t k) {
  if (b == e) return b;
  std::uint32_t len = e - b;
  const std::uint64_t* base = K + b;
  while (len > 1) {
    const std::uint32_t half = len / 2;
    base += half & (0u - static_cast<std::uint32_t>(base[half - 1] < k));
    len -= half;
  }
  return static_cast<std::uint32_t>(base - K) + (base[0] < k ? 1u : 0u);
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

// The candidates of a cover, gathered without a branch per run of cells (a run holds a few
// slots: a loop per run mispredicts its exit) and tested in one loop. An entry is a run (its
// shift and the coarse box's faces shifted by it) and a finer slot.
struct CoverBatch {
  static constexpr unsigned kCap = 2048, kRuns = 256, kStore = 8;
  // test_cover prefetches the finer slot kAhead entries on (as CandidateBatch does); past n the
  // entries are stale slots of the same grid (or 0).
  static constexpr unsigned kAhead = 32;
  struct Run {
    double off[3];  // the coarse box's translation, shift * period
    int sh[3];      // the cell shift seen from the finer object (the pair shift less wraps)
  };
  std::uint64_t at[kCap + kAhead] = {};  // run << 32 | finer slot
  Run runs[kRuns];
  unsigned n = 0, nr = 0;
};

// Tests the gathered candidates against the coarse slot cs and empties the batch. Unwrapped
// finer members (F.wrapped() false): the pair shift is the run's for every candidate and its
// translation is precomputed, tested by overlap_shifted_flat's expressions (axis_overlap).
template <bool Periodic>
void test_cover(CoverBatch& cb, const Slot* fs, const Slot& cs, bool finer_wrapped,
                const double* period, WorkerPairs& out) {
  const unsigned m = cb.n;
  out.reserve_more(m);
  out.candidates += m;
  const std::uint64_t* e = cb.at;
  const CoverBatch::Run* runs = cb.runs;
  const std::uint32_t cid = cs.id;
  PairWriter w(out);
  if (Periodic && finer_wrapped) {
    const int cw[3] = {cs.wrap[0], cs.wrap[1], cs.wrap[2]};
    const double p[3] = {period[0], period[1], period[2]};
    const Aabb cbox = cs.box;
    for (unsigned i = 0; i < m; ++i) {
      __builtin_prefetch(&fs[e[i + CoverBatch::kAhead] & 0xffffffffu]);
      const CoverBatch::Run& r = runs[e[i] >> 32];
      const Slot& f = fs[e[i] & 0xffffffffu];
      const int sh[3] = {r.sh[0] + f.wrap[0] - cw[0], r.sh[1] + f.wrap[1] - cw[1],
                         r.sh[2] + f.wrap[2] - cw[2]};
      w.put(overlap_shifted_flat(f.box, cbox, sh, p), f.id, cid, sh);
    }
  } else {
    for (unsigned i = 0; i < m; ++i) {
      __builtin_prefetch(&fs[e[i + CoverBatch::kAhead] & 0xffffffffu]);
      const CoverBatch::Run& r = runs[e[i] >> 32];
      const Slot& f = fs[e[i] & 0xffffffffu];
      const bool keep =
          axis_overlap(f.box.lo[0], f.box.hi[0], cs.box.lo[0], cs.box.hi[0], r.off[0]) &
          axis_overlap(f.box.lo[1], f.box.hi[1], cs.box.lo[1], cs.box.hi[1], r.off[1]) &
          axis_overlap(f.box.lo[2], f.box.hi[2], cs.box.lo[2], cs.box.hi[2], r.off[2]);
      w.put(keep, f.id, cid, r.sh);
    }
  }
  w.commit(out);
  cb.n = 0;
  cb.nr = 0;
}

// Coarse slots [c0, c1) of C against the finer grid F (geometry gf): `start` holds the cell
// starts (cell_starts) when `dense`, else the column starts (column_starts), the runs then
// found by a search in their column.
template <bool Periodic>
void scan_covers(const GridGeometry& gf, const CellGrid& F, const std::uint32_t* start, bool dense,
                 const CellGrid& C, std::size_t c0, std::size_t c1, WorkerPairs& out) {
  const std::uint64_t* K = F.keys.data();
  const double reach = 0.5 * gf.cell_size;
  const double period[3] = {gf.ax[0].period, gf.ax[1].period, gf.ax[2].period};
  const Slot* fs = F.slot.data();
  const bool finer_wrapped = F.wrapped();
  const std::int64_t ny = gf.ax[1].n, nz = gf.ax[2].n;
  CoverBatch cb;
  for (std::size_t c = c0; c < c1; ++c) {
    const Slot& cs = C.slot[c];
    std::int64_t lo[3], hi[3];
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      double l, h;
      slot_interval<Periodic>(gf, cs, k, l, h);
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
        const std::uint32_t* col = start + (cx * ny + cy) * (dense ? nz : 1);
        if (col[0] == col[dense ? nz : 1]) continue;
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
          std::uint32_t e0, e1;
          if (dense) {
            e0 = col[z0];
            e1 = col[z1 + 1];
          } else {
            e0 = lower_key(K, col[0], col[1], base + static_cast<std::uint64_t>(z0));
            e1 = lower_key(K, e0, col[1], base + static_cast<std::uint64_t>(z1) + 1);
          }
          if (cb.nr == CoverBatch::kRuns || cb.n + CoverBatch::kStore > CoverBatch::kCap)
              [[unlikely]]
            test_cover<Periodic>(cb, fs, cs, finer_wrapped, period, out);
          // The image shift of the coarse box seen from the finer object: -(sx, sy, sz).
          CoverBatch::Run& r = cb.runs[cb.nr];
          r.sh[0] = static_cast<int>(-sx) - (finer_wrapped ? 0 : cs.wrap[0]);
          r.sh[1] = static_cast<int>(-sy) - (finer_wrapped ? 0 : cs.wrap[1]);
          r.sh[2] = static_cast<int>(-sz) - (finer_wrapped ? 0 : cs.wrap[2]);
          for (int k = 0; k < 3; ++k) r.off[k] = static_cast<double>(r.sh[k]) * period[k];
          // kStore entries stored unconditionally (counted by the run's length), the rest of a
          // long run in a loop.
          const std::uint32_t count = e1 - e0;
          const std::uint64_t e = (std::uint64_t{cb.nr} << 32) | e0;
          std::uint64_t* p = cb.at + cb.n;
#pragma GCC unroll 8
          for (unsigned k = 0; k < CoverBatch::kStore; ++k) p[k] = e + k;
          cb.n += std::min<std::uint32_t>(count, CoverBatch::kStore);
          ++cb.nr;
          if (count > CoverBatch::kStore) [[unlikely]] {
            for (std::uint32_t k = CoverBatch::kStore; k < count; ++k) {
              if (cb.n == CoverBatch::kCap) {
                // The run stays: keep it as the batch's only run after the flush.
                const CoverBatch::Run keep = cb.runs[cb.nr - 1];
                test_cover<Periodic>(cb, fs, cs, finer_wrapped, period, out);
                cb.runs[0] = keep;
                cb.nr = 1;
              }
              cb.at[cb.n++] = (std::uint64_t{cb.nr - 1} << 32) | (e0 + k);
            }
          }
        }
      }
    }
    test_cover<Periodic>(cb, fs, cs, finer_wrapped, period, out);
  }
}

}  // namespace mgcd::detail
