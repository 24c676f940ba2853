#pragma once
// Parallel drivers of the scans in scan.hpp: split the anchors into fixed blocks (the same for
// any thread count), pick the lookup (sorted cursors, or the hash when one is given) and the
// periodic or open variant. Internal to mgcd::core.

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
// Every object of the finer grid F against the natives of the coarse grid C (geometry gc).
void scan_coarse(const GridGeometry& gc, const CellGrid& C, const CellHash* hash_c,
                 const CellGrid& F, PairSink& sink);

[[nodiscard]] inline bool is_periodic(const GridGeometry& g) noexcept {
  return g.ax[0].periodic || g.ax[1].periodic || g.ax[2].periodic;
}

}  // namespace mgcd::detail
