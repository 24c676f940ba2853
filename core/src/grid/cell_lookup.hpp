#pragma once
// How a scan finds target keys: a galloping cursor over sorted keys (the sorted storage), or a
// hash lookup of each non-empty cell (the hash storage). Internal to mgcd::core.

#include <algorithm>
#include <cstdint>

#include "grid/cell_grid.hpp"
#include "grid/cell_hash.hpp"

namespace mgcd::detail {

// First index p >= 0 with keys[p] >= k, galloping from the caller's last position `pos` in
// either direction (consecutive anchors ask for nearly consecutive keys: O(1) amortised, no
// binary search over the whole array — the NBS idea). Updates pos.
inline std::size_t seek_key(const Slot* keys, std::size_t n, std::size_t& pos,
                            std::uint64_t k) {
  std::size_t p = pos;
  if (p < n && keys[p].key < k) {
    std::size_t lo = p + 1, hi = p + 1, step = 1;
    while (hi < n && keys[hi].key < k) {
      lo = hi + 1;
      hi = lo + step;
      step <<= 1;
    }
    hi = std::min(hi, n);
    p = static_cast<std::size_t>(std::lower_bound(keys + lo, keys + hi, k, [](const Slot& a, std::uint64_t v) { return a.key < v; }) - keys);
  } else if (p > 0 && keys[p - 1].key >= k) {
    std::size_t hi = p - 1, lo = 0, step = 1;
    for (;;) {
      if (hi < step) {
        lo = 0;
        break;
      }
      lo = hi - step;
      if (keys[lo].key < k) {
        ++lo;
        break;
      }
      hi = lo;
      step <<= 1;
    }
    p = static_cast<std::size_t>(std::lower_bound(keys + lo, keys + hi, k, [](const Slot& a, std::uint64_t v) { return a.key < v; }) - keys);
  }
  pos = p;
  return p;
}

class HashedLookup {
 public:
  explicit HashedLookup(const CellHash& h) : hash_(h) {}
  template <class F>
  void for_range(int /*slot*/, std::uint64_t klo, std::uint64_t khi, F&& f) {
    for (std::uint64_t k = klo; k <= khi; ++k) {
      const std::uint32_t c = hash_.find(k);
      if (c != CellHash::kNone) f(c);
    }
  }

 private:
  const CellHash& hash_;
};

}  // namespace mgcd::detail
