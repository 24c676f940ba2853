#pragma once
// The pair scans over grid cells (paper Sec. II, lines 4-8 of the pseudocode) for the hash
// storage: each neighbour cell is looked up in the hash of non-empty cells. Templates over the
// lookup and periodicity. The sorted storage uses the slot scans of scan_slots.hpp instead.
// Internal to mgcd::core.
//
//  scan_cells<Self=true>:  natives of a level against themselves. Each unordered pair of cells
//      is visited once, from the lower key (the half stencil, also correct when a periodic axis
//      has only 1 or 2 cells, where several images of one cell are neighbours).
//  scan_cells<Self=false>: natives against the finer targets of the same grid: full stencil.
//  scan_queries:           objects of a finer grid against a coarser grid's natives (each
//      object is binned once, at its own level: the HGrid strategy), over the coarse cells its
//      box can reach.

#include <algorithm>
#include <array>
#include <cstdint>

#include "grid/cell_grid.hpp"
#include "grid/grid_geometry.hpp"
#include "grid/overlap.hpp"
#include "grid/pair_sink.hpp"

namespace mgcd::detail {

struct ZRun {
  std::int64_t lo, hi;
  int shift;
};

// Groups the z images into runs of consecutive cells with the same shift, sorted by cell.
inline int z_runs(const AxisImage* zs, int nz, ZRun* runs) {
  int nr = 0;
  for (int t = 0; t < nz; ++t) {
    if (nr > 0 && runs[nr - 1].shift == zs[t].shift && runs[nr - 1].hi + 1 == zs[t].c) {
      runs[nr - 1].hi = zs[t].c;
    } else {
      runs[nr++] = ZRun{zs[t].c, zs[t].c, zs[t].shift};
    }
  }
  // At most 4 runs: insertion sort (std::sort trips GCC 12's array-bounds analysis here).
  for (int a = 1; a < nr; ++a)
    for (int b = a; b > 0 && runs[b].lo < runs[b - 1].lo; --b) std::swap(runs[b], runs[b - 1]);
  return nr;
}

template <bool Periodic>
struct PairTester {
  const CellGrid& A;
  const CellGrid& B;
  double period[3];
  WorkerPairs& out;

  // Tests slots [a0, a1) of A against [b0, b1) of B, b's cell image shifted by s.
  // Mode 0: all pairs. Mode 1: same cell, no shift: only b > a. Mode 2: same cell with a
  // shift: all ordered pairs but a == b.
  void test(std::uint32_t a0, std::uint32_t a1, std::uint32_t b0, std::uint32_t b1, const int* s,
            int mode) {
    for (std::uint32_t sa = a0; sa < a1; ++sa) {
      const Aabb& a = A.slot[sa].box;
      std::uint32_t sb = mode == 1 ? sa + 1 : b0;
      for (; sb < b1; ++sb) {
        if (mode == 2 && sb == sa) continue;
        const Aabb& b = B.slot[sb].box;
        ++out.candidates;
        if constexpr (Periodic) {
          const auto& wa = A.slot[sa].wrap;
          const auto& wb = B.slot[sb].wrap;
          const int sh[3] = {s[0] + wa[0] - wb[0], s[1] + wa[1] - wb[1], s[2] + wa[2] - wb[2]};
          if (overlap_shifted(a, b, sh, period)) out.emit(A.slot[sa].id, B.slot[sb].id, sh);
        } else {
          if (overlap_open(a, b)) {
            static constexpr int zero[3] = {0, 0, 0};
            out.emit(A.slot[sa].id, B.slot[sb].id, zero);
          }
        }
      }
    }
  }
};

template <bool Periodic>
PairTester<Periodic> make_tester(const GridGeometry& g, const CellGrid& A, const CellGrid& B,
                                 WorkerPairs& out) {
  return PairTester<Periodic>{A, B, {g.ax[0].period, g.ax[1].period, g.ax[2].period}, out};
}

// Anchor cells [c0, c1) of A against B (A == B when Self).
template <bool Self, bool Periodic, class Lookup>
void scan_cells(const GridGeometry& g, const CellGrid& A, const CellGrid& B, Lookup& lookup,
                std::size_t c0, std::size_t c1, WorkerPairs& out) {
  auto tester = make_tester<Periodic>(g, A, B, out);
  const std::uint64_t zmax = g.z_max();
  AxisImage xs[3], ys[3], zs[3];
  ZRun runs[3];
  for (std::size_t ca = c0; ca < c1; ++ca) {
    const std::uint64_t ka = A.cell_key[ca];
    std::int64_t x, y, z;
    g.decode(ka, x, y, z);
    const int nxs = axis_images(g.ax[0], x - 1, x + 1, xs);
    const int nys = axis_images(g.ax[1], y - 1, y + 1, ys);
    const int nzs = axis_images(g.ax[2], z - 1, z + 1, zs);
    const int nr = z_runs(zs, nzs, runs);
    const std::uint32_t a0 = A.cell_start[ca], a1 = A.cell_start[ca + 1];
    for (int xi = 0; xi < nxs; ++xi) {
      for (int yi = 0; yi < nys; ++yi) {
        const std::uint64_t base = g.column(xs[xi].c, ys[yi].c);
        if constexpr (Self) {
          if (base + zmax < ka) continue;  // the whole column lies below the anchor
        }
        const int slot = xs[xi].slot * 3 + ys[yi].slot;
        for (int r = 0; r < nr; ++r) {
          const int s[3] = {xs[xi].shift, ys[yi].shift, runs[r].shift};
          lookup.for_range(slot, base + static_cast<std::uint64_t>(runs[r].lo),
                           base + static_cast<std::uint64_t>(runs[r].hi), [&](std::size_t cb) {
                             int mode = 0;
                             if constexpr (Self) {
                               if (cb < ca) return;
                               if (cb == ca) {
                                 if (s[0] == 0 && s[1] == 0 && s[2] == 0) {
                                   mode = 1;
                                 } else {
                                   // Of an image pair (+s, -s) only the positive one.
                                   const int lead = s[0] != 0 ? s[0] : (s[1] != 0 ? s[1] : s[2]);
                                   if (lead < 0) return;
                                   mode = 2;
                                 }
                               }
                             }
                             tester.test(a0, a1, B.cell_start[cb], B.cell_start[cb + 1], s, mode);
                           });
        }
      }
    }
  }
}

// The coarse cells (with their periodic images) that a query slot's box, grown by `reach`,
// can reach: per axis up to 4 images. False when some axis has none.
template <bool Periodic>
inline bool query_images(const GridGeometry& gc, const Slot& q, double reach,
                         AxisImage (&img)[3][4], int* counts) {
  for (int k = 0; k < 3; ++k) {
    double lo, hi;
    slot_interval<Periodic>(gc, q, k, lo, hi);
    const std::int64_t clo = gc.coord(k, lo - reach);
    const std::int64_t chi = std::min(gc.coord(k, hi + reach), clo + 3);
    counts[k] = axis_images(gc.ax[k], clo, chi, img[k]);
    if (counts[k] == 0) return false;
  }
  return true;
}

// Slots [q0, q1) of the finer grid F against the coarse grid C (geometry gc). `reach` bounds
// half the longest side of C's natives: a coarse box overlapping q has its centre within
// [q.lo - reach, q.hi + reach].
template <bool Periodic, class Lookup>
void scan_queries(const GridGeometry& gc, const CellGrid& C, double reach, const CellGrid& F,
                  Lookup& lookup, std::size_t q0, std::size_t q1, WorkerPairs& out) {
  // Anchor = the query (F), partner = coarse (C).
  auto tester = make_tester<Periodic>(gc, F, C, out);
  AxisImage img[3][4];
  ZRun runs[4];
  for (std::size_t sq = q0; sq < q1; ++sq) {
    int counts[3];
    if (!query_images<Periodic>(gc, F.slot[sq], reach, img, counts)) continue;
    const int nr = z_runs(img[2], counts[2], runs);
    for (int xi = 0; xi < counts[0]; ++xi) {
      for (int yi = 0; yi < counts[1]; ++yi) {
        const std::uint64_t base = gc.column(img[0][xi].c, img[1][yi].c);
        const int slot = std::min(img[0][xi].slot, 2) * 3 + std::min(img[1][yi].slot, 2);
        for (int r = 0; r < nr; ++r) {
          const int s[3] = {img[0][xi].shift, img[1][yi].shift, runs[r].shift};
          lookup.for_range(slot, base + static_cast<std::uint64_t>(runs[r].lo),
                           base + static_cast<std::uint64_t>(runs[r].hi), [&](std::size_t cb) {
                             tester.test(static_cast<std::uint32_t>(sq),
                                         static_cast<std::uint32_t>(sq + 1), C.cell_start[cb],
                                         C.cell_start[cb + 1], s, 0);
                           });
        }
      }
    }
  }
}

}  // namespace mgcd::detail
