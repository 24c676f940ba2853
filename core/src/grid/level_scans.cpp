#include "grid/level_scans.hpp"

#include "grid/cell_lookup.hpp"
#include "grid/scan.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {
constexpr std::size_t kCellGrain = 256;
constexpr std::size_t kQueryGrain = 512;

// Runs fn(lookup, worker buffer, begin, end) over blocks of [0, count) with the lookup that
// `hash` selects.
template <class Fn>
void for_blocks(std::size_t count, std::size_t grain, const CellGrid& target, const CellHash* hash,
                PairSink& sink, Fn&& fn) {
  par::parallel_for(0, count, grain, [&](std::size_t b, std::size_t e) {
    WorkerPairs& out = sink.local();
    if (hash != nullptr) {
      HashedLookup lookup(*hash);
      fn(lookup, out, b, e);
    } else {
      SortedLookup lookup(target);
      fn(lookup, out, b, e);
    }
  });
}
}  // namespace

void scan_self(const GridGeometry& g, const CellGrid& A, const CellHash* hash, PairSink& sink) {
  const bool periodic = is_periodic(g);
  for_blocks(A.cells(), kCellGrain, A, hash, sink,
             [&](auto& lookup, WorkerPairs& out, std::size_t b, std::size_t e) {
               if (periodic)
                 scan_cells<true, true>(g, A, A, lookup, b, e, out);
               else
                 scan_cells<true, false>(g, A, A, lookup, b, e, out);
             });
}

void scan_cross(const GridGeometry& g, const CellGrid& A, const CellGrid& B,
                const CellHash* hash_b, PairSink& sink) {
  if (B.size() == 0) return;
  const bool periodic = is_periodic(g);
  for_blocks(A.cells(), kCellGrain, B, hash_b, sink,
             [&](auto& lookup, WorkerPairs& out, std::size_t b, std::size_t e) {
               if (periodic)
                 scan_cells<false, true>(g, A, B, lookup, b, e, out);
               else
                 scan_cells<false, false>(g, A, B, lookup, b, e, out);
             });
}

void scan_coarse(const GridGeometry& gc, const CellGrid& C, const CellHash* hash_c,
                 const CellGrid& F, PairSink& sink) {
  if (C.size() == 0 || F.size() == 0) return;
  const bool periodic = is_periodic(gc);
  const double reach = 0.5 * gc.cell_size;
  for_blocks(F.size(), kQueryGrain, C, hash_c, sink,
             [&](auto& lookup, WorkerPairs& out, std::size_t b, std::size_t e) {
               if (periodic)
                 scan_queries<true>(gc, C, reach, F, lookup, b, e, out);
               else
                 scan_queries<false>(gc, C, reach, F, lookup, b, e, out);
             });
}

}  // namespace mgcd::detail
