#include "grid/level_scans.hpp"

#include <algorithm>

#include "grid/cell_lookup.hpp"
#include "grid/scan_covers.hpp"
#include "grid/scan.hpp"
#include "grid/scan_slots.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {
constexpr std::size_t kCellGrain = 256;
constexpr std::size_t kSlotGrain = 1024;
constexpr std::size_t kCoverGrain = 8;  // coarse objects per block: each covers many cells

// Runs fn(out, begin, end) over fixed blocks of [0, count), each with its worker's buffer.
template <class Fn>
void for_blocks(std::size_t count, std::size_t grain, PairSink& sink, Fn&& fn) {
  par::parallel_for(0, count, grain, [&](std::size_t b, std::size_t e) { fn(sink.local(), b, e); });
}
}  // namespace

void scan_self(const GridGeometry& g, const CellGrid& A, const CellHash* hash, PairSink& sink) {
  const bool periodic = is_periodic(g);
  if (hash != nullptr) {
    for_blocks(A.cells(), kCellGrain, sink, [&](WorkerPairs& out, std::size_t b, std::size_t e) {
      HashedLookup lookup(*hash);
      if (periodic)
        scan_cells<true, true>(g, A, A, lookup, b, e, out);
      else
        scan_cells<true, false>(g, A, A, lookup, b, e, out);
    });
    return;
  }
  for_blocks(A.size(), kSlotGrain, sink, [&](WorkerPairs& out, std::size_t b, std::size_t e) {
    if (periodic)
      scan_slots<true, true>(g, A, A, b, e, out);
    else
      scan_slots<true, false>(g, A, A, b, e, out);
  });
}

void scan_cross(const GridGeometry& g, const CellGrid& A, const CellGrid& B,
                const CellHash* hash_b, PairSink& sink) {
  if (B.size() == 0) return;
  const bool periodic = is_periodic(g);
  if (hash_b != nullptr) {
    for_blocks(A.cells(), kCellGrain, sink, [&](WorkerPairs& out, std::size_t b, std::size_t e) {
      HashedLookup lookup(*hash_b);
      if (periodic)
        scan_cells<false, true>(g, A, B, lookup, b, e, out);
      else
        scan_cells<false, false>(g, A, B, lookup, b, e, out);
    });
    return;
  }
  for_blocks(A.size(), kSlotGrain, sink, [&](WorkerPairs& out, std::size_t b, std::size_t e) {
    if (periodic)
      scan_slots<false, true>(g, A, B, b, e, out);
    else
      scan_slots<false, false>(g, A, B, b, e, out);
  });
}

namespace {
// Is a table of every cell of F (scan_covers' dense mode) O(N)?
bool dense_cover_table(const GridGeometry& gf, const CellGrid& F) {
  return gf.cell_count() <= 4.0 * static_cast<double>(F.size()) + 4096.0;
}
}  // namespace

bool covers_cheaper(const GridGeometry& gc, const CellGrid& C, const GridGeometry& gf,
                    const CellGrid& F) {
  // F's runs come from a table of every cell or, too many cells for that, of every column
  // (and a search in the column); either table must stay O(N).
  const double limit = 4.0 * static_cast<double>(F.size()) + 4096.0;
  const bool dense = dense_cover_table(gf, F);
  if (!dense && static_cast<double>(gf.ax[0].n) * static_cast<double>(gf.ax[1].n) > limit)
    return false;
  // Cells per axis that a finer query reaches on C, and a coarse cover reaches on F: a box of
  // side <= the level's cell grown by the other's half cell on each side.
  const double grown = gc.cell_size + gf.cell_size;
  double q_cols = 1.0, q_cells = 1.0, c_cols = 1.0, c_cells = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double a = std::min(grown / gc.ax[k].edge + 1.0, static_cast<double>(gc.ax[k].n));
    const double b = std::min(grown / gf.ax[k].edge + 1.0, static_cast<double>(gf.ax[k].n));
    q_cells *= a;
    c_cells *= b;
    if (k < 2) {
      q_cols *= a;
      c_cols *= b;
    }
  }
  // Relative costs (ns, as in cost_model.cpp): a query or cover's setup, a column read (a
  // dense-table column; a cover's column: table loads and a run's setup), a candidate test.
  constexpr double kSetup = 5.0, kQueryColumn = 7.0, kTest = 6.0;
  const double kCoverColumn = dense ? 12.0 : 30.0;
  const double nc = static_cast<double>(C.size()), nf = static_cast<double>(F.size());
  const double queries = nf * (kSetup + q_cols * kQueryColumn +
                               q_cells * (nc / gc.cell_count()) * kTest);
  const double covers = nc * (kSetup + c_cols * kCoverColumn +
                              c_cells * (nf / gf.cell_count()) * kTest);
  return covers < queries;
}

void scan_coarse(const GridGeometry& gc, const CellGrid& C, const CellHash* hash_c,
                 const GridGeometry& gf, const CellGrid& F, HugeVector<std::uint32_t>& columns,
                 PairSink& sink) {
  if (C.size() == 0 || F.size() == 0) return;
  const bool periodic = is_periodic(gc);
  if (hash_c == nullptr && covers_cheaper(gc, C, gf, F)) {
    const bool dense = dense_cover_table(gf, F);
    if (dense)
      cell_starts(gf, F, columns);
    else
      column_starts(gf, F, columns);
    const std::uint32_t* cols = columns.data();
    const bool periodic_f = is_periodic(gf);
    for_blocks(C.size(), kCoverGrain, sink, [&](WorkerPairs& out, std::size_t b, std::size_t e) {
      if (periodic_f)
        scan_covers<true>(gf, F, cols, dense, C, b, e, out);
      else
        scan_covers<false>(gf, F, cols, dense, C, b, e, out);
    });
    return;
  }
  const double reach = 0.5 * gc.cell_size;
  for_blocks(F.size(), kSlotGrain, sink, [&](WorkerPairs& out, std::size_t b, std::size_t e) {
    if (hash_c != nullptr) {
      HashedLookup lookup(*hash_c);
      if (periodic)
        scan_queries<true>(gc, C, reach, F, lookup, b, e, out);
      else
        scan_queries<false>(gc, C, reach, F, lookup, b, e, out);
    } else if (!C.dense_start.empty()) {
      if (periodic)
        scan_dense_queries<true>(gc, C, reach, F, b, e, out);
      else
        scan_dense_queries_open(gc, C, reach, F, b, e, out);
    } else if (periodic) {
      scan_slot_queries<true>(gc, C, reach, F, b, e, out);
    } else {
      scan_slot_queries_open(gc, C, reach, F, b, e, out);
    }
  });
}

}  // namespace mgcd::detail
