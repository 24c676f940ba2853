#pragma once
// Parallel drivers of the scans in scan.hpp: split the anchors into fixed blocks (the same for
// any thread count), pick the lookup (sorted cursors, or the hash when one is given) and the
// periodic or open variant. Internal to mgcd::core.

#include <cstdint>
#include <vector>

#include "grid/cell_grid.hpp"
#include "grid/cell_hash.hpp"
#include "grid/grid_geometry.hpp"
#include "grid/pair_sink.hpp"

namespace mgcd::detail {

// Natives of A against each other (half stencil).
void scan_self(const GridGeometry& g, const CellGrid& A, const CellHash* hash, PairSink& sink);
// Natives of A against the finer targets B of the same geometry (full stencil).
void scan_cross(const GridGeometry& g, const CellGrid& A, const CellGrid& B,
                const CellHash* hash_b, PairSink& sink);
// Every object of the finer grid F (geometry gf) against the natives of the coarse grid C
// (geometry gc): the finer objects query C, or (sorted storage, when the estimate says it is
// cheaper: few coarse objects) the coarse objects scan the cells of F they cover — the same
// pairs either way. `columns` is scratch for the latter.
void scan_coarse(const GridGeometry& gc, const CellGrid& C, const CellHash* hash_c,
                 const GridGeometry& gf, const CellGrid& F, HugeVector<std::uint32_t>& columns,
                 PairSink& sink);
// Is scanning from the coarse side (scan_covers.hpp) estimated cheaper than the queries?
[[nodiscard]] bool covers_cheaper(const GridGeometry& gc, const CellGrid& C,
                                  const GridGeometry& gf, const CellGrid& F);

[[nodiscard]] inline bool is_periodic(const GridGeometry& g) noexcept {
  return g.ax[0].periodic || g.ax[1].periodic || g.ax[2].periodic;
}

}  // namespace mgcd::detail
