#pragma once
// The sorted-storage pair scans: anchors walk their grid's slots in key order; for each stencil
// column a cursor walks the target slots of the key window [z-1, z+1] of that column. Slots,
// not cells: no cell table is read, and at the low occupancies of real inputs (about one object
// per non-empty cell) this halves the memory traffic of the cell-based scan. Internal.
//
//  scan_slots<Self=true>:  natives against natives of the same grid; a pair is tested from the
//      anchor with the lower key (same key: the lower slot), the half stencil.
//  scan_slots<Self=false>: natives against the finer targets binned on the same cells.
//  scan_slot_queries:      finer objects against a coarser grid (single insert, HGrid).

#include <algorithm>
#include <cstdint>

#include "grid/cell_grid.hpp"
#include "grid/cell_lookup.hpp"
#include "grid/grid_geometry.hpp"
#include "grid/overlap.hpp"
#include "grid/pair_sink.hpp"
#include "grid/scan.hpp"

namespace mgcd::detail {

template <bool Periodic>
inline void test_slot_pair(const CellGrid& A, std::size_t a, const CellGrid& B, std::size_t b,
                           const int* s, const double* period, WorkerPairs& out) {
  ++out.candidates;
  if constexpr (Periodic) {
    const auto& wa = A.slot[a].wrap;
    const auto& wb = B.slot[b].wrap;
    const int sh[3] = {s[0] + wa[0] - wb[0], s[1] + wa[1] - wb[1], s[2] + wa[2] - wb[2]};
    if (overlap_shifted(A.slot[a].box, B.slot[b].box, sh, period))
      out.emit(A.slot[a].id, B.slot[b].id, sh);
  } else {
    if (overlap_open(A.slot[a].box, B.slot[b].box)) {
      static constexpr int zero[3] = {0, 0, 0};
      out.emit(A.slot[a].id, B.slot[b].id, zero);
    }
  }
}

// First index >= c whose key is >= k, over keys padded as CellGrid::keys (n real ones). The
// cursors of consecutive anchors move a step or two: the step is counted over the next keys
// without a branch, four and then four more; a longer jump (a new row, the end of a face
// segment) gallops, then halves without branches.
inline std::size_t count_below(const std::uint64_t* K, std::uint64_t k) {
  return std::size_t{K[0] < k} + std::size_t{K[1] < k} + std::size_t{K[2] < k} +
         std::size_t{K[3] < k};
}
inline std::size_t advance_key(const std::uint64_t* K, std::size_t n, std::size_t c,
                               std::uint64_t k) {
  std::size_t step = count_below(K + c, k);
  c += step;
  if (step == 4) [[unlikely]] {
    step = count_below(K + c, k);
    c += step;
    if (step == 4) {
      std::size_t lo = c, gap = 8;  // K[lo - 1] < k
      while (lo + gap < n && K[lo + gap] < k) {
        lo += gap + 1;
        gap <<= 1;
      }
      // The answer lies in [lo, lo + gap] (K[n] is kKeyEnd >= k): branch-free halving.
      std::size_t len = std::min(gap, n - lo) + 1;
      const std::uint64_t* base = K + lo;
      while (len > 1) {
        const std::size_t half = len / 2;
        base += (base[half - 1] < k) ? half : 0;
        len -= half;
      }
      c = static_cast<std::size_t>(base - K);
    }
  }
  return c;
}

// Candidate pairs (anchor slot of A, slot of B) of interior anchors, gathered without a branch
// per stencil window and tested in batches. Most windows hold zero or one slot, so a loop per
// window, or per anchor, would mispredict on most of them; a batch loop runs hundreds of times.
template <bool Periodic>
struct CandidateBatch {
  static constexpr unsigned kCap = 512;
  // Room kept for one anchor's windows (each stores three entries unconditionally).
  static constexpr unsigned kSlack = 32;
  std::uint64_t at[kCap];  // anchor << 32 | candidate
  unsigned n = 0;

  // Before an anchor's windows: test the batch if it may not hold them.
  void make_room(const CellGrid& A, const CellGrid& B, const double* period, WorkerPairs& out) {
    if (n > kCap - kSlack) [[unlikely]]
      test(A, B, period, out);
  }
  // Appends (a, b) for the slots b from c on whose key is <= khi (the keys from c on are >= the
  // window's low key). At most ten calls per make_room().
  void take(const CellGrid& A, const CellGrid& B, const double* period, WorkerPairs& out,
            std::uint64_t a, const std::uint64_t* K, std::size_t c, std::uint64_t khi) {
    unsigned m = n;
    const unsigned t =
        unsigned{K[c] <= khi} + unsigned{K[c + 1] <= khi} + unsigned{K[c + 2] <= khi};
    const std::uint64_t e = (a << 32) | c;
    std::uint64_t* p = at + m;
    p[0] = e;
    p[1] = e + 1;
    p[2] = e + 2;
    m += t;
    if (t == 3) [[unlikely]] {
      for (std::size_t b = c + 3; K[b] <= khi; ++b) {
        if (m == kCap) {
          n = m;
          test(A, B, period, out);
          m = 0;
        }
        at[m++] = (a << 32) | b;
      }
      if (m > kCap - kSlack) {  // keep the room of the anchor's other windows
        n = m;
        test(A, B, period, out);
        m = 0;
      }
    }
    n = m;
  }
  // Tests the gathered pairs (no cell shift: interior anchors) and empties the batch.
  void test(const CellGrid& A, const CellGrid& B, const double* period, WorkerPairs& out) {
    const unsigned m = n;
    out.reserve_more(m);
    out.candidates += m;
    const Slot* sa = A.slot.data();
    const Slot* sb = B.slot.data();
    for (unsigned i = 0; i < m; ++i) {
      const Slot& x = sa[at[i] >> 32];
      const Slot& y = sb[at[i] & 0xffffffffu];
      if constexpr (Periodic) {
        const int sh[3] = {x.wrap[0] - y.wrap[0], x.wrap[1] - y.wrap[1], x.wrap[2] - y.wrap[2]};
        out.put(overlap_shifted_flat(x.box, y.box, sh, period), x.id, y.id, sh);
      } else {
        out.put_open(overlap_open_flat(x.box, y.box), x.id, y.id);
      }
    }
    n = 0;
  }
};

// Interior anchors (no neighbour cell outside the grid, none across a periodic face) take a
// fast path: fixed key offsets per stencil column, forward-only cursors over the packed keys,
// the candidates gathered branch-free. The rest (faces, periodic wraps, grids of one or two
// cells per axis) take the general path.
template <bool Self, bool Periodic>
void scan_slots(const GridGeometry& g, const CellGrid& A, const CellGrid& B, std::size_t a0,
                std::size_t a1, WorkerPairs& out) {
  const Slot* kb = B.slot.data();
  const std::uint64_t* KA = A.keys.data();
  const std::uint64_t* KB = B.keys.data();
  const std::size_t nb = B.size();
  const double period[3] = {g.ax[0].period, g.ax[1].period, g.ax[2].period};
  const std::uint64_t zmax = g.z_max();

  // Fast path: the columns as key offsets (unsigned wrap-around arithmetic for negatives).
  const std::uint64_t dy = std::uint64_t{1} << g.bits_z;
  const std::uint64_t dx = std::uint64_t{1} << (g.bits_y + g.bits_z);
  constexpr int kWindows = Self ? 4 : 9;
  std::uint64_t delta[kWindows];
  int windows = 0;
  if constexpr (Self) {
    // The anchor's own column is scanned from the slot after it; these four lie above it.
    delta[windows++] = dy;
    delta[windows++] = dx - dy;
    delta[windows++] = dx;
    delta[windows++] = dx + dy;
  } else {
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        delta[windows++] = static_cast<std::uint64_t>(i) * dx + static_cast<std::uint64_t>(j) * dy;
  }
  for (std::uint64_t& d : delta) d -= 1;  // offsets of the windows' low keys
  std::size_t fast[kWindows] = {};
  bool fast_ready = false;
  const std::int64_t nx = g.ax[0].n, ny = g.ax[1].n, nz = g.ax[2].n;
  CandidateBatch<Periodic> cand;

  std::size_t cursor[9] = {};
  AxisImage xs[3], ys[3], zs[3];
  ZRun runs[3];
  std::uint64_t prev_key = ~std::uint64_t{0};
  int nxs = 0, nys = 0, nr = 0;
  for (std::size_t a = a0; a < a1; ++a) {
    const std::uint64_t ka = KA[a];
    std::int64_t x, y, z;
    g.decode(ka, x, y, z);
    const bool interior =
        (x >= 1) & (x + 1 < nx) & (y >= 1) & (y + 1 < ny) & (z >= 1) & (z + 1 < nz);
    if (interior) [[likely]] {
      if (!fast_ready) [[unlikely]] {
        for (int w = 0; w < kWindows; ++w)
          fast[w] = static_cast<std::size_t>(std::lower_bound(KB, KB + nb, ka + delta[w]) - KB);
        fast_ready = true;
      }
      cand.make_room(A, B, period, out);
      if constexpr (Self) cand.take(A, B, period, out, a, KB, a + 1, ka + 1);
#pragma GCC unroll 9
      for (int w = 0; w < kWindows; ++w) {
        const std::uint64_t klo = ka + delta[w];
        fast[w] = advance_key(KB, nb, fast[w], klo);
        cand.take(A, B, period, out, a, KB, fast[w], klo + 2);
      }
      continue;
    }
    if (ka != prev_key) {  // neighbours of a new cell
      prev_key = ka;
      nxs = axis_images(g.ax[0], x - 1, x + 1, xs);
      nys = axis_images(g.ax[1], y - 1, y + 1, ys);
      const int nzs = axis_images(g.ax[2], z - 1, z + 1, zs);
      nr = z_runs(zs, nzs, runs);
    }
    for (int xi = 0; xi < nxs; ++xi) {
      for (int yi = 0; yi < nys; ++yi) {
        const std::uint64_t base = g.column(xs[xi].c, ys[yi].c);
        if constexpr (Self) {
          if (base + zmax < ka) continue;  // the whole column lies below the anchor
        }
        std::size_t& cur = cursor[xs[xi].slot * 3 + ys[yi].slot];
        for (int r = 0; r < nr; ++r) {
          const std::uint64_t klo = base + static_cast<std::uint64_t>(runs[r].lo);
          const std::uint64_t khi = base + static_cast<std::uint64_t>(runs[r].hi);
          if constexpr (Self) {
            if (khi < ka) continue;
          }
          const int s[3] = {xs[xi].shift, ys[yi].shift, runs[r].shift};
          bool zero = true;
          int lead = 0;
          if constexpr (Self) {
            zero = s[0] == 0 && s[1] == 0 && s[2] == 0;
            lead = s[0] != 0 ? s[0] : (s[1] != 0 ? s[1] : s[2]);
          }
          std::size_t b = seek_key(kb, nb, cur, klo);
          if constexpr (Self) {
            // Same key, no shift: only the slots after the anchor.
            if (zero && klo <= ka && ka <= khi && b <= a) {
              while (b < nb && kb[b].key < ka) ++b;
              if (b <= a) b = a + 1;
            }
          }
          for (; b < nb && kb[b].key <= khi; ++b) {
            if constexpr (Self) {
              const std::uint64_t k = kb[b].key;
              if (k < ka) continue;
              if (k == ka) {
                if (zero ? b <= a : (lead < 0 || b == a)) continue;
              }
            }
            test_slot_pair<Periodic>(A, a, B, b, s, period, out);
          }
        }
      }
    }
  }
  cand.test(A, B, period, out);
}

// Slots [q0, q1) of the finer grid F against the coarse grid C (geometry gc); `reach` bounds
// half the longest side of C's natives.
template <bool Periodic>
void scan_slot_queries(const GridGeometry& gc, const CellGrid& C, double reach, const CellGrid& F,
                       std::size_t q0, std::size_t q1, WorkerPairs& out) {
  const Slot* kc = C.slot.data();
  const std::size_t nc = C.size();
  const double period[3] = {gc.ax[0].period, gc.ax[1].period, gc.ax[2].period};
  std::size_t cursor[9] = {};
  AxisImage img[3][4];
  ZRun runs[4];
  for (std::size_t q = q0; q < q1; ++q) {
    int counts[3];
    if (!query_images<Periodic>(gc, F.slot[q], reach, img, counts)) continue;
    const int nr = z_runs(img[2], counts[2], runs);
    for (int xi = 0; xi < counts[0]; ++xi) {
      for (int yi = 0; yi < counts[1]; ++yi) {
        const std::uint64_t base = gc.column(img[0][xi].c, img[1][yi].c);
        std::size_t& cur = cursor[std::min(img[0][xi].slot, 2) * 3 + std::min(img[1][yi].slot, 2)];
        for (int r = 0; r < nr; ++r) {
          const int s[3] = {img[0][xi].shift, img[1][yi].shift, runs[r].shift};
          const std::uint64_t khi = base + static_cast<std::uint64_t>(runs[r].hi);
          for (std::size_t b = seek_key(kc, nc, cur, base + static_cast<std::uint64_t>(runs[r].lo));
               b < nc && kc[b].key <= khi; ++b)
            test_slot_pair<Periodic>(F, q, C, b, s, period, out);
        }
      }
    }
  }
}

// Open-grid span of the coarse cells a query box can reach, clipped to the grid: lo(k) =
// floor((box.lo - reach - origin) / edge) as lo * inv - c_lo, hi likewise; a span that misses
// the grid comes out empty (lo > hi). Clipping before the integer conversion keeps it in range;
// a box just below the grid may scan cell 0 in vain (truncation towards zero), never miss one.
struct OpenReach {
  double inv[3], c_lo[3], c_hi[3], top[3];
  OpenReach(const GridGeometry& gc, double reach) {
    for (int k = 0; k < 3; ++k) {
      inv[k] = gc.ax[k].inv_edge;
      c_lo[k] = (reach + gc.ax[k].origin) * inv[k];
      c_hi[k] = (reach - gc.ax[k].origin) * inv[k];
      top[k] = static_cast<double>(gc.ax[k].n - 1);
    }
  }
  bool span(const Aabb& box, std::int64_t* lo, std::int64_t* hi) const {
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const double tl = std::min(std::max(box.lo[k] * inv[k] - c_lo[k], 0.0), top[k] + 1.0);
      const double th = std::min(std::max(box.hi[k] * inv[k] + c_hi[k], -1.0), top[k]);
      lo[k] = static_cast<std::int64_t>(tl);
      hi[k] = th < 0.0 ? -1 : static_cast<std::int64_t>(th);
      ok &= lo[k] <= hi[k];
    }
    return ok;
  }
};

// As scan_slot_queries, for an all-open grid: one cursor window per column of the reach.
inline void scan_slot_queries_open(const GridGeometry& gc, const CellGrid& C, double reach,
                                   const CellGrid& F, std::size_t q0, std::size_t q1,
                                   WorkerPairs& out) {
  const Slot* kc = C.slot.data();
  const std::size_t nc = C.size();
  const double period[3] = {0.0, 0.0, 0.0};
  static constexpr int kNoShift[3] = {0, 0, 0};
  std::size_t cursor[9] = {};
  const OpenReach r(gc, reach);
  for (std::size_t q = q0; q < q1; ++q) {
    std::int64_t lo[3], hi[3];
    if (!r.span(F.slot[q].box, lo, hi)) continue;
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        const std::uint64_t base = gc.column(x, y);
        const std::uint64_t khi = base + static_cast<std::uint64_t>(hi[2]);
        std::size_t& cur =
            cursor[std::min<std::int64_t>(x - lo[0], 2) * 3 + std::min<std::int64_t>(y - lo[1], 2)];
        for (std::size_t b = seek_key(kc, nc, cur, base + static_cast<std::uint64_t>(lo[2]));
             b < nc && kc[b].key <= khi; ++b)
          test_slot_pair<false>(F, q, C, b, kNoShift, period, out);
      }
  }
}

// As scan_dense_queries, for an all-open grid: the reach is clipped to the grid, and each
// column of it is one contiguous slot range of the dense table (two loads).
inline void scan_dense_queries_open(const GridGeometry& gc, const CellGrid& C, double reach,
                                    const CellGrid& F, std::size_t q0, std::size_t q1,
                                    WorkerPairs& out) {
  const std::uint32_t* start = C.dense_start.data();
  const double period[3] = {0.0, 0.0, 0.0};
  static constexpr int kNoShift[3] = {0, 0, 0};
  const std::int64_t ny = gc.ax[1].n, nz = gc.ax[2].n;
  const OpenReach r(gc, reach);
  for (std::size_t q = q0; q < q1; ++q) {
    std::int64_t lo[3], hi[3];
    if (!r.span(F.slot[q].box, lo, hi)) continue;
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        const std::uint64_t base = static_cast<std::uint64_t>((x * ny + y) * nz);
        const std::uint32_t b1 = start[base + static_cast<std::uint64_t>(hi[2]) + 1];
        for (std::uint32_t b = start[base + static_cast<std::uint64_t>(lo[2])]; b < b1; ++b)
          test_slot_pair<false>(F, q, C, b, kNoShift, period, out);
      }
  }
}

// As scan_slot_queries, against a coarse grid with a dense cell table: every cell of the
// query's reach is one table load, no cursor.
template <bool Periodic>
void scan_dense_queries(const GridGeometry& gc, const CellGrid& C, double reach, const CellGrid& F,
                        std::size_t q0, std::size_t q1, WorkerPairs& out) {
  const std::uint32_t* start = C.dense_start.data();
  const double period[3] = {gc.ax[0].period, gc.ax[1].period, gc.ax[2].period};
  AxisImage img[3][4];
  for (std::size_t q = q0; q < q1; ++q) {
    int counts[3];
    if (!query_images<Periodic>(gc, F.slot[q], reach, img, counts)) continue;
    for (int xi = 0; xi < counts[0]; ++xi)
      for (int yi = 0; yi < counts[1]; ++yi)
        for (int zi = 0; zi < counts[2]; ++zi) {
          const std::uint64_t d = gc.dense(img[0][xi].c, img[1][yi].c, img[2][zi].c);
          const std::uint32_t b0 = start[d], b1 = start[d + 1];
          if (b0 == b1) continue;
          const int s[3] = {img[0][xi].shift, img[1][yi].shift, img[2][zi].shift};
          for (std::uint32_t b = b0; b < b1; ++b)
            test_slot_pair<Periodic>(F, q, C, b, s, period, out);
        }
  }
}

}  // namespace mgcd::detail
