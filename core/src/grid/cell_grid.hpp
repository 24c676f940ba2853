#pragma once
// The cells of one object set on one grid level, NBS-style: objects radix-sorted by cell key
// into slots, boxes copied into slot order so neighbours sit side by side for the pair tests.
// The sorted scans walk the slot keys directly; the CSR of non-empty cells (key, start) is built
// only for the hash lookups and for boxing. Buffers are kept between builds (no allocation when
// warm). Internal to mgcd::core.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "grid/grid_geometry.hpp"
#include "grid/huge_alloc.hpp"
#include "mgcd/core/geometry.hpp"
#include "mgcd/core/radix_sort.hpp"

namespace mgcd::detail {

// One object in cell order: its key, box, id and periodic wrap in one cache line, so a pair
// test touches one line per candidate.
struct alignas(64) Slot {
  std::uint64_t key;
  Aabb box;
  std::uint32_t id;
  std::array<std::int8_t, 4> wrap;  // periodic wrap of the centre, per axis (0 when open)
};
static_assert(sizeof(Slot) == 64);

// The interval of slot s's box on axis k in the frame where its centre lies in the grid: on a
// periodic axis of g, moved back by the slot's whole periods (its wrap).
template <bool Periodic>
inline void slot_interval(const GridGeometry& g, const Slot& s, int k, double& lo,
                          double& hi) noexcept {
  lo = s.box.lo[k];
  hi = s.box.hi[k];
  if constexpr (Periodic) {
    if (g.ax[k].periodic) {
      const double w = static_cast<double>(s.wrap[k]) * g.ax[k].period;
      lo -= w;
      hi -= w;
    }
  }
}

// The slot keys again, packed (eight to a cache line) for the scans' window searches, followed
// by kKeyPad copies of kKeyEnd (above every key: keys have at most 62 bits), so a search may
// read a few keys past the end without a bounds check.
inline constexpr std::size_t kKeyPad = 8;
inline constexpr std::uint64_t kKeyEnd = ~std::uint64_t{0};

struct CellGrid {
  // CSR over the non-empty cells, in increasing key order (only when built with_cells).
  HugeVector<std::uint64_t> cell_key;
  HugeVector<std::uint32_t> cell_start;  // size cells() + 1
  HugeVector<Slot> slot;                 // objects in key order
  HugeVector<std::uint64_t> keys;        // slot[s].key at s, then kKeyPad x kKeyEnd
  // Optional dense table over every cell (row-major, see GridGeometry::dense): the slots of
  // cell d are [dense_start[d], dense_start[d+1]). Built only for small coarse grids that are
  // queried at random (single insert), where it replaces a cursor seek by one load.
  HugeVector<std::uint32_t> dense_start;

  // Builds the cells of `count` objects: ids[k] if ids is not null, else k.
  void build(const GridGeometry& g, std::span<const Aabb> boxes, const std::uint32_t* ids,
             std::size_t count, bool with_cells);

  // Non-empty cells (counted on every build; the CSR arrays exist only with_cells).
  [[nodiscard]] std::size_t cells() const noexcept { return cell_count_; }
  // Builds dense_start for geometry g (after build()).
  void build_dense(const GridGeometry& g);
  [[nodiscard]] std::size_t size() const noexcept { return slot.size(); }
  // Does some member's centre lie outside the periodic domain (a non-zero wrap)? When neither
  // grid of a scan has one, the shift of a pair found without a cell shift is zero.
  [[nodiscard]] bool wrapped() const noexcept { return wrapped_; }
  [[nodiscard]] std::size_t bytes() const noexcept;

  // An object on its way to its slot: the key pass's output, radix-sorted by key.
  struct Item {
    std::uint64_t key;
    std::uint32_t id;
    std::array<std::int8_t, 4> wrap;
  };
  static_assert(sizeof(Item) == 16);

 private:
  HugeVector<Item> items_, items_tmp_;
  // The items of an open grid whose keys fit 32 bits, packed as key << 32 | id (8 bytes: half
  // the sort's traffic); only one of items_ and packed_ is filled by a build.
  HugeVector<std::uint64_t> packed_, packed_tmp_;
  std::vector<std::uint32_t> block_heads_;  // one per block of 32768 slots
  std::vector<std::uint32_t> block_wraps_;  // the key pass's wraps, one per block
  std::size_t cell_count_ = 0;
  bool wrapped_ = false;
  RadixScratch radix_;
};

// First slot of each index index(x, y, z) of F's cells (geometry g) and the end: start[k] ..
// start[k + 1] are the slots of index k, for `indices` indices; the index must grow with the key
// (slots are in key order). Counts, then an exclusive scan: no branch per slot (a fill loop per
// slot mispredicts). The dense cell table, and the cover scan's cell and column tables.
template <class Index>
void slot_starts(const GridGeometry& g, const CellGrid& F, std::size_t indices, Index index,
                 HugeVector<std::uint32_t>& start) {
  start.assign(indices + 1, 0);
  for (std::size_t s = 0; s < F.size(); ++s) {
    std::int64_t x, y, z;
    g.decode(F.keys[s], x, y, z);
    ++start[static_cast<std::size_t>(index(x, y, z)) + 1];
  }
  for (std::size_t k = 1; k <= indices; ++k) start[k] += start[k - 1];
}

// Cell of a member box of an all-open grid (clamped; the origin is the lowest member centre).
inline std::uint64_t member_key_open(const GridGeometry& g, const Aabb& b) noexcept {
  std::int64_t c[3];
  for (int k = 0; k < 3; ++k) {
    const double t = (center(b, k) - g.ax[k].origin) * g.ax[k].inv_edge;
    const auto v = static_cast<std::int64_t>(t > 0.0 ? t : 0.0);
    c[k] = v < g.ax[k].n ? v : g.ax[k].n - 1;
  }
  return g.key(c[0], c[1], c[2]);
}

// Cell of a member box (clamped) and its wrap, per axis.
inline std::uint64_t member_key(const GridGeometry& g, const Aabb& b,
                                std::array<std::int8_t, 4>& wrap) noexcept {
  std::int64_t c[3];
  for (int k = 0; k < 3; ++k) {
    int w = 0;
    const double xw = g.wrapped(k, center(b, k), w);
    wrap[k] = static_cast<std::int8_t>(w);
    c[k] = g.member_coord(k, xw);
  }
  wrap[3] = 0;
  return g.key(c[0], c[1], c[2]);
}

}  // namespace mgcd::detail
