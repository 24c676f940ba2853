#include "grid/cell_grid.hpp"

#include <algorithm>
#include <bit>

#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {
constexpr std::size_t kBlock = 32768;
constexpr std::size_t kPrefetch = 32;
}  // namespace

void CellGrid::build(const GridGeometry& g, std::span<const Aabb> boxes, const std::uint32_t* ids,
                     std::size_t count, bool with_cells) {
  items_.resize(count);
  const bool open = !(g.ax[0].periodic || g.ax[1].periodic || g.ax[2].periodic);
  // Locals for the loop: an Item holds int8 members, so a store of one may alias anything, and
  // the geometry and pointers would be reloaded from memory after every item.
  const Aabb* bx = boxes.data();
  Item* items = items_.data();
  // The key pass runs over the radix sort's blocks and counts its first digit as it goes
  // (radix_sort_counted): one read of the items fewer.
  static_assert(kBlock == kRadixBlock);
  const std::size_t blocks = (count + kBlock - 1) / kBlock;
  const bool counted = count > 64 && g.key_bits > 0;
  const std::size_t buckets =
      counted ? std::size_t{1} << radix_digit_bits(count, g.key_bits) : std::size_t{0};
  if (counted) radix_.histogram.resize(blocks * buckets);
  std::uint32_t* hist = radix_.histogram.data();
  block_wraps_.assign(blocks, 0);
  std::uint32_t* wraps_out = block_wraps_.data();
  par::parallel_for(
      0, blocks, 1,
      [&, bx, items, ids, open, hist, buckets, wraps_out](std::size_t b0, std::size_t b1) {
        const GridGeometry gl = g;
        const std::uint64_t mask = buckets - 1;
        for (std::size_t blk = b0; blk < b1; ++blk) {
          std::uint32_t* h = hist + blk * buckets;
          if (buckets != 0) std::fill(h, h + buckets, 0u);
          std::uint32_t wraps = 0;
          const std::size_t e = std::min(count, (blk + 1) * kBlock);
          for (std::size_t k = blk * kBlock; k < e; ++k) {
            const std::uint32_t i = ids ? ids[k] : static_cast<std::uint32_t>(k);
            Item it;
            it.id = i;
            if (open) {
              it.key = member_key_open(gl, bx[i]);
              it.wrap = {0, 0, 0, 0};
            } else {
              it.key = member_key(gl, bx[i], it.wrap);
              wraps |= std::bit_cast<std::uint32_t>(it.wrap);
            }
            items[k] = it;
            if (buckets != 0) ++h[it.key & mask];
          }
          wraps_out[blk] = wraps;
        }
      });
  wrapped_ =
      std::any_of(block_wraps_.begin(), block_wraps_.end(), [](std::uint32_t w) { return w != 0; });
  if (counted)
    radix_sort_counted(
        items_, items_tmp_, g.key_bits, [](const Item& it) { return it.key; }, radix_);
  else
    radix_sort(
        items_, items_tmp_, g.key_bits, [](const Item& it) { return it.key; }, radix_);

  slot.resize(count);
  keys.resize(count + kKeyPad);
  std::fill(keys.begin() + static_cast<std::ptrdiff_t>(count), keys.end(), kKeyEnd);
  dense_start.clear();
  block_heads_.assign(blocks + 1, 0);
  // Locals for the loop (a Slot holds int8 members: see the key pass).
  const Item* it_sorted = items_.data();
  Slot* slots = slot.data();
  std::uint64_t* kout = keys.data();
  std::uint32_t* heads_out = block_heads_.data();
  par::parallel_for(0, blocks, 1, [=](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t e = std::min(count, (b + 1) * kBlock);
      std::uint32_t heads = 0;
      for (std::size_t s = b * kBlock; s < e; ++s) {
        // The boxes are read in cell order, at random: prefetch both lines of a box a few dozen
        // slots ahead (twice the throughput of waiting for each miss, measured).
        if (s + kPrefetch < e) {
          const char* ahead = reinterpret_cast<const char*>(&bx[it_sorted[s + kPrefetch].id]);
          __builtin_prefetch(ahead);
          __builtin_prefetch(ahead + sizeof(Aabb) - 1);
        }
        const Item it = it_sorted[s];
        slots[s] = Slot{it.key, bx[it.id], it.id, it.wrap};
        kout[s] = it.key;
        heads += (s == 0 || it_sorted[s - 1].key != it.key) ? 1u : 0u;
      }
      heads_out[b] = heads;
    }
  });
  const std::uint32_t cells = par::exclusive_scan(block_heads_);
  cell_count_ = cells;
  if (!with_cells) {
    cell_key.clear();
    cell_start.clear();
    return;
  }
  cell_key.resize(cells);
  cell_start.resize(static_cast<std::size_t>(cells) + 1);
  cell_start[cells] = static_cast<std::uint32_t>(count);
  par::parallel_for(0, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t e = std::min(count, (b + 1) * kBlock);
      std::uint32_t c = block_heads_[b];
      for (std::size_t s = b * kBlock; s < e; ++s) {
        if (s == 0 || items_[s - 1].key != items_[s].key) {
          cell_key[c] = items_[s].key;
          cell_start[c] = static_cast<std::uint32_t>(s);
          ++c;
        }
      }
    }
  });
}

void CellGrid::build_dense(const GridGeometry& g) {
  const auto cells = static_cast<std::size_t>(g.cell_count());
  dense_start.assign(cells + 1, 0);
  // Counts per cell, then an exclusive scan: slots are already in the same (key) order.
  for (const Slot& s : slot) {
    std::int64_t x, y, z;
    g.decode(s.key, x, y, z);
    ++dense_start[g.dense(x, y, z) + 1];
  }
  for (std::size_t d = 1; d <= cells; ++d) dense_start[d] += dense_start[d - 1];
}

std::size_t CellGrid::bytes() const noexcept {
  return capacity_bytes(cell_key) + capacity_bytes(cell_start) + capacity_bytes(slot) +
         capacity_bytes(keys) + capacity_bytes(dense_start) + capacity_bytes(items_) +
         capacity_bytes(items_tmp_) + capacity_bytes(block_heads_) + capacity_bytes(block_wraps_) +
         radix_.bytes();
}

}  // namespace mgcd::detail
