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

#include "grid/candidate_batch.hpp"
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

// Index of the first key >= k at or after the cursor's last answer, or before it (a jump back
// to an earlier column): forward counted steps, backward a binary search. Updates cur.
inline std::size_t seek_packed(const std::uint64_t* K, std::size_t n, std::size_t& cur,
                               std::uint64_t k) {
  if (cur > 0 && K[cur - 1] >= k) [[unlikely]]
    cur = static_cast<std::size_t>(std::lower_bound(K, K + cur, k) - K);
  else
    cur = advance_key(K, n, cur, k);
  return cur;
}

// A stencil neighbour's cell coordinate c (one step outside [0, n) at most) mapped onto the grid:
// on a periodic axis wrapped by one period, its shift in s; false when it lies off an open axis.
inline bool neighbour_image(bool periodic, std::int64_t n, std::int64_t& c, int& s) {
  if (c >= 0 && c < n) return true;
  if (!periodic) return false;
  s = c < 0 ? -1 : 1;
  c -= s * n;
  return true;
}

// A face anchor a of a half-stencil scan (key ka, cell x, y, z), every periodic axis of 3
// cells or more: its 9 neighbour columns with their images, each column's z window as one or
// two runs (a periodic z face), the runs wholly below the anchor's key skipped and its own run
// begun after it — the candidates, tests and pairs of the general path below, without its
// branch per candidate. cursor: one per column (dx, dy).
template <bool Periodic>
void scan_face_anchor(const GridGeometry& g, const CellGrid& A, const CellGrid& B, std::size_t a,
                      std::uint64_t ka, std::int64_t x, std::int64_t y, std::int64_t z,
                      std::size_t* cursor, const double* period, WorkerPairs& out) {
  const std::uint64_t* K = B.keys.data();
  const std::size_t nb = B.size();
  const Slot& sa = A.slot[a];
  const std::int64_t nx = g.ax[0].n, ny = g.ax[1].n, nz = g.ax[2].n;
  // z runs: cells [lo, hi] with shift s.
  std::int64_t zl[2], zh[2];
  int zs[2], nzr = 0;
  if (g.ax[2].periodic && z == 0) {
    zl[nzr] = nz - 1, zh[nzr] = nz - 1, zs[nzr++] = -1;
    zl[nzr] = 0, zh[nzr] = 1, zs[nzr++] = 0;
  } else if (g.ax[2].periodic && z == nz - 1) {
    zl[nzr] = nz - 2, zh[nzr] = nz - 1, zs[nzr++] = 0;
    zl[nzr] = 0, zh[nzr] = 0, zs[nzr++] = 1;
  } else {
    zl[nzr] = std::max<std::int64_t>(z - 1, 0), zh[nzr] = std::min(z + 1, nz - 1), zs[nzr++] = 0;
  }
  for (int dx = -1; dx <= 1; ++dx) {
    std::int64_t cx = x + dx;
    int sx = 0;
    if (!neighbour_image(g.ax[0].periodic, nx, cx, sx)) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      std::int64_t cy = y + dy;
      int sy = 0;
      if (!neighbour_image(g.ax[1].periodic, ny, cy, sy)) continue;
      const std::uint64_t base = g.column(cx, cy);
      std::size_t& cur = cursor[(dx + 1) * 3 + (dy + 1)];
      for (int r = 0; r < nzr; ++r) {
        const std::uint64_t klo = base + static_cast<std::uint64_t>(zl[r]);
        const std::uint64_t khi = base + static_cast<std::uint64_t>(zh[r]);
        if (khi < ka) continue;
        std::size_t b = seek_packed(K, nb, cur, klo);
        if (klo <= ka) b = a + 1;  // the anchor's own run (shift 0): the slots after it
        // The run's end: eight keys counted without a branch (the padding's kKeyEnd stops
        // a count past the end), a longer run in a loop.
        std::size_t e = b;
#pragma GCC unroll 8
        for (int k = 0; k < 8; ++k) e += std::size_t{K[b + k] <= khi};
        if (e == b + 8) [[unlikely]]
          while (K[e] <= khi) ++e;
        if (e == b) continue;
        out.reserve_more(e - b);
        out.candidates += e - b;
        const int s[3] = {sx, sy, zs[r]};
        for (; b < e; ++b) {
          const Slot& sb = B.slot[b];
          if constexpr (Periodic) {
            const int sh[3] = {s[0] + sa.wrap[0] - sb.wrap[0], s[1] + sa.wrap[1] - sb.wrap[1],
                               s[2] + sa.wrap[2] - sb.wrap[2]};
            out.put(overlap_shifted_flat(sa.box, sb.box, sh, period), sa.id, sb.id, sh);
          } else {
            out.put_open(overlap_open_flat(sa.box, sb.box), sa.id, sb.id);
          }
        }
      }
    }
  }
}

// scan_slots' general path, for an anchor beside a face, across a periodic face or on a grid
// of one or two cells per axis: the stencil's columns with their images and shifts (made once
// per anchor cell), a cursor per column over the target slots.
template <bool Self, bool Periodic>
struct GeneralStencil {
  AxisImage xs[3], ys[3], zs[3];
  ZRun runs[3];
  std::uint64_t prev_key = ~std::uint64_t{0};
  int nxs = 0, nys = 0, nr = 0;
  std::size_t cursor[9] = {};

  void scan(const GridGeometry& g, const CellGrid& A, const CellGrid& B, std::size_t a,
            std::uint64_t ka, std::int64_t x, std::int64_t y, std::int64_t z, const double* period,
            WorkerPairs& out) {
    const Slot* kb = B.slot.data();
    const std::size_t nb = B.size();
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
          if (base + g.z_max() < ka) continue;  // the whole column lies below the anchor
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
};

// Interior anchors (no neighbour cell outside the grid, none across a periodic face) take a
// fast path: fixed key offsets per stencil column, forward-only cursors over the packed keys,
// the candidates gathered branch-free. The rest (faces, periodic wraps, grids of one or two
// cells per axis) take the general path.
template <bool Self, bool Periodic>
void scan_slots(const GridGeometry& g, const CellGrid& A, const CellGrid& B, std::size_t a0,
                std::size_t a1, WorkerPairs& out) {
  const std::uint64_t* KA = A.keys.data();
  const std::uint64_t* KB = B.keys.data();
  const std::size_t nb = B.size();
  const double period[3] = {g.ax[0].period, g.ax[1].period, g.ax[2].period};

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
  cand.shifted = Periodic && (A.wrapped() || B.wrapped());

  // Face anchors of a half stencil take scan_face_anchor when every periodic axis has 3 cells
  // or more (no cell is then its own neighbour's image).
  bool faces_direct = Self;
  for (int k = 0; k < 3; ++k) faces_direct &= !g.ax[k].periodic || g.ax[k].n >= 3;
  std::size_t face_cursor[9] = {};
  GeneralStencil<Self, Periodic> general;
  // The half stencil's windows lie at x and x + 1, and their keys beside an open y or z face
  // fall into no member's cell (see GridGeometry): only periodic axes have faces to take the
  // general path (their neighbours across the face are images). The full stencil reads x - 1.
  const bool ox = Self && !g.ax[0].periodic, oy = Self && !g.ax[1].periodic,
             oz = Self && !g.ax[2].periodic;
  for (std::size_t a = a0; a < a1; ++a) {
    const std::uint64_t ka = KA[a];
    std::int64_t x, y, z;
    g.decode(ka, x, y, z);
    const bool interior = (ox | ((x >= 1) & (x + 1 < nx))) & (oy | ((y >= 1) & (y + 1 < ny))) &
                          (oz | ((z >= 1) & (z + 1 < nz)));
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
    if constexpr (Self) {
      if (faces_direct) {
        scan_face_anchor<Periodic>(g, A, B, a, ka, x, y, z, face_cursor, period, out);
        continue;
      }
    }
    general.scan(g, A, B, a, ka, x, y, z, period, out);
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
// column of it is one contiguous slot range of the dense table (two loads). The reach of a
// finer object spans at most two coarse cells per axis unless it straddles a face (a chance of
// its side over the coarse cell): the 2 x 2 columns are gathered without branches (a column
// outside the span is an empty range), the rest on a rarely taken path.
inline void scan_dense_queries_open(const GridGeometry& gc, const CellGrid& C, double reach,
                                    const CellGrid& F, std::size_t q0, std::size_t q1,
                                    WorkerPairs& out) {
  const std::uint32_t* start = C.dense_start.data();
  const double period[3] = {0.0, 0.0, 0.0};
  const std::int64_t ny = gc.ax[1].n, nz = gc.ax[2].n;
  const auto sy = static_cast<std::uint64_t>(nz), sx = static_cast<std::uint64_t>(ny * nz);
  const OpenReach r(gc, reach);
  CandidateBatch<false> cand;
  for (std::size_t q = q0; q < q1; ++q) {
    std::int64_t lo[3], hi[3];
    if (!r.span(F.slot[q].box, lo, hi)) continue;
    cand.make_room(F, C, period, out);
    const auto z0 = static_cast<std::uint64_t>(lo[2]);
    const auto z1 = static_cast<std::uint64_t>(hi[2]) + 1;
    auto column = [&](std::uint64_t base, bool valid) {
      const std::uint32_t b0 = start[base + z0], b1 = start[base + z1];
      cand.take_range(F, C, period, out, q, b0, valid ? b1 - b0 : 0u);
    };
    // A column outside the span is read at the span's first one (a valid index), as empty.
    const bool x2 = lo[0] + 1 <= hi[0], y2 = lo[1] + 1 <= hi[1];
    const auto b00 = static_cast<std::uint64_t>((lo[0] * ny + lo[1]) * nz);
    const std::uint64_t b01 = b00 + (y2 ? sy : 0), b10 = b00 + (x2 ? sx : 0);
    const std::uint64_t b11 = b10 + (y2 ? sy : 0);
    column(b00, true);
    column(b01, y2);
    column(b10, x2);
    column(b11, x2 && y2);
    if (hi[0] > lo[0] + 1 || hi[1] > lo[1] + 1) [[unlikely]] {
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          if (x > lo[0] + 1 || y > lo[1] + 1) {
            cand.make_room(F, C, period, out);
            column(static_cast<std::uint64_t>((x * ny + y) * nz), true);
          }
    }
  }
  cand.test(F, C, period, out);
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
