#include "grid/cell_grid.hpp"

#include <algorithm>
#include <bit>

#include "mgcd/core/assert.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {
constexpr std::size_t kBlock = 32768;
constexpr std::size_t kPrefetch = 32;

// A packed item (open grid, keys of at most 32 bits): key << 32 | id.
std::uint64_t pack_item(std::uint64_t key, std::uint32_t id) { return key << 32 | id; }
std::uint64_t packed_key(std::uint64_t v) { return v >> 32; }
std::uint32_t packed_id(std::uint64_t v) { return static_cast<std::uint32_t>(v); }

// The key pass over one block of the radix sort's blocks: each object's cell key (and wrap) into
// the items, the sort's first digit counted in h (when buckets != 0). Compact: an item is
// key << 32 | id (open grid, keys of at most 32 bits: half the bytes for the sort to move).
// Returns the block's wraps OR-ed (0 on an open grid).
template <bool Compact, class It>
std::uint32_t key_block(const GridGeometry& g, const Aabb* bx, const std::uint32_t* ids, It* items,
                        std::size_t k0, std::size_t k1, bool open, std::uint32_t* h,
                        std::size_t buckets) {
  const std::uint64_t mask = buckets - 1;
  std::uint32_t wraps = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = ids ? ids[k] : static_cast<std::uint32_t>(k);
    std::uint64_t key;
    if constexpr (Compact) {
      key = member_key_open(g, bx[i]);
      items[k] = pack_item(key, i);
    } else {
      CellGrid::Item it;
      it.id = i;
      if (open) {
        it.key = member_key_open(g, bx[i]);
        it.wrap = {0, 0, 0, 0};
      } else {
        it.key = member_key(g, bx[i], it.wrap);
        wraps |= std::bit_cast<std::uint32_t>(it.wrap);
      }
      items[k] = it;
      key = it.key;
    }
    if (buckets != 0) ++h[key & mask];
  }
  return wraps;
}

// The slots [s0, s1) in sorted order: each box copied from the caller's array (read at random:
// both its lines prefetched a few dozen slots ahead, twice the throughput of waiting for each
// miss, measured) and the packed keys. Returns the number of cells that begin in the range.
template <bool Compact, class It>
std::uint32_t gather_block(const Aabb* bx, const It* sorted, Slot* slots, std::uint64_t* kout,
                           std::size_t s0, std::size_t s1) {
  auto id_of = [](const It& it) {
    if constexpr (Compact)
      return packed_id(it);
    else
      return it.id;
  };
  auto key_of = [](const It& it) {
    if constexpr (Compact)
      return packed_key(it);
    else
      return it.key;
  };
  std::uint32_t heads = 0;
  for (std::size_t s = s0; s < s1; ++s) {
    if (s + kPrefetch < s1) {
      const char* ahead = reinterpret_cast<const char*>(&bx[id_of(sorted[s + kPrefetch])]);
      __builtin_prefetch(ahead);
      __builtin_prefetch(ahead + sizeof(Aabb) - 1);
    }
    const It it = sorted[s];
    const std::uint32_t id = id_of(it);
    const std::uint64_t key = key_of(it);
    if constexpr (Compact)
      slots[s] = Slot{key, bx[id], id, {0, 0, 0, 0}};
    else
      slots[s] = Slot{key, bx[id], id, it.wrap};
    kout[s] = key;
    heads += (s == 0 || key_of(sorted[s - 1]) != key) ? 1u : 0u;
  }
  return heads;
}

}  // namespace

void CellGrid::build(const GridGeometry& g, std::span<const Aabb> boxes, const std::uint32_t* ids,
                     std::size_t count, bool with_cells) {
  const bool open = !(g.ax[0].periodic || g.ax[1].periodic || g.ax[2].periodic);
  const bool compact = open && g.key_bits <= 32;
  // Locals for the loops: an Item or a Slot holds int8 members, so a store of one may alias
  // anything, and the geometry and pointers would be reloaded from memory after every item.
  const Aabb* bx = boxes.data();
  if (compact) {
    packed_.resize(count);
    items_.clear();
  } else {
    items_.resize(count);
    packed_.clear();
  }
  Item* items = items_.data();
  std::uint64_t* packed = packed_.data();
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
      [&, bx, items, packed, ids, open, hist, buckets, wraps_out](std::size_t b0, std::size_t b1) {
        const GridGeometry gl = g;
        for (std::size_t blk = b0; blk < b1; ++blk) {
          std::uint32_t* h = hist + blk * buckets;
          if (buckets != 0) std::fill(h, h + buckets, 0u);
          const std::size_t k0 = blk * kBlock, k1 = std::min(count, (blk + 1) * kBlock);
          wraps_out[blk] = compact ? key_block<true>(gl, bx, ids, packed, k0, k1, open, h, buckets)
                                   : key_block<false>(gl, bx, ids, items, k0, k1, open, h, buckets);
        }
      });
  wrapped_ =
      std::any_of(block_wraps_.begin(), block_wraps_.end(), [](std::uint32_t w) { return w != 0; });
  auto sort = [&](auto& data, auto& tmp, auto key) {
    if (counted)
      radix_sort_counted(data, tmp, g.key_bits, key, radix_);
    else
      radix_sort(data, tmp, g.key_bits, key, radix_);
  };
  if (compact)
    sort(packed_, packed_tmp_, [](std::uint64_t v) { return packed_key(v); });
  else
    sort(items_, items_tmp_, [](const Item& it) { return it.key; });

  slot.resize(count);
  keys.resize(count + kKeyPad);
  std::fill(keys.begin() + static_cast<std::ptrdiff_t>(count), keys.end(), kKeyEnd);
  dense_start.clear();
  block_heads_.assign(blocks + 1, 0);
  const Item* it_sorted = items_.data();
  const std::uint64_t* packed_sorted = packed_.data();
  Slot* slots = slot.data();
  std::uint64_t* kout = keys.data();
  std::uint32_t* heads_out = block_heads_.data();
  par::parallel_for(0, blocks, 1, [=](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t s0 = b * kBlock, s1 = std::min(count, (b + 1) * kBlock);
      heads_out[b] = compact ? gather_block<true>(bx, packed_sorted, slots, kout, s0, s1)
                             : gather_block<false>(bx, it_sorted, slots, kout, s0, s1);
    }
  });
  const std::uint32_t cells = par::exclusive_scan(block_heads_);
  cell_count_ = cells;
  if constexpr (asserts_enabled()) {
    for (std::size_t s = 0; s < count; ++s) {
      MGCD_ASSERT(slots[s].id < boxes.size(), "a slot's id names one of the boxes");
      MGCD_ASSERT(s == 0 || kout[s - 1] <= kout[s], "slots sorted by cell key");
    }
  }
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
        if (s == 0 || keys[s - 1] != keys[s]) {
          cell_key[c] = keys[s];
          cell_start[c] = static_cast<std::uint32_t>(s);
          ++c;
        }
      }
    }
  });
}

void CellGrid::build_dense(const GridGeometry& g) {
  slot_starts(
      g, *this, static_cast<std::size_t>(g.cell_count()),
      [&g](std::int64_t x, std::int64_t y, std::int64_t z) { return g.dense(x, y, z); },
      dense_start);
}

std::size_t CellGrid::bytes() const noexcept {
  return capacity_bytes(cell_key) + capacity_bytes(cell_start) + capacity_bytes(slot) +
         capacity_bytes(keys) + capacity_bytes(dense_start) + capacity_bytes(items_) +
         capacity_bytes(items_tmp_) + capacity_bytes(packed_) + capacity_bytes(packed_tmp_) +
         capacity_bytes(block_heads_) + capacity_bytes(block_wraps_) + radix_.bytes();
}

}  // namespace mgcd::detail
