#include "grid/level_scans.hpp"

#include "grid/cell_lookup.hpp"
#include "grid/scan.hpp"
#include "grid/scan_slots.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {
constexpr std::size_t kCellGrain = 256;
constexpr std::size_t kSlotGrain = 1024;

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

void scan_coarse(const GridGeometry& gc, const CellGrid& C, const CellHash* hash_c,
                 const CellGrid& F, PairSink& sink) {
  if (C.size() == 0 || F.size() == 0) return;
  const bool periodic = is_periodic(gc);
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
