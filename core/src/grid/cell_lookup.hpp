#pragma once
// How a pair scan finds the target cells of a key range: by cursors over the sorted keys (NBS:
// consecutive anchors ask for nearly consecutive keys, so a cursor per stencil column moves
// forward by O(1) on average, no binary search), or by hashing each key. Internal.

#include <algorithm>
#include <cstdint>

#include "grid/cell_grid.hpp"
#include "grid/cell_hash.hpp"

namespace mgcd::detail {

class SortedLookup {
 public:
  explicit SortedLookup(const CellGrid& g) : keys_(g.cell_key.data()), n_(g.cells()) {}

  // Calls f(cell) for every non-empty cell with key in [klo, khi], in key order.
  template <class F>
  void for_range(int slot, std::uint64_t klo, std::uint64_t khi, F&& f) {
    std::size_t p = seek(pos_[slot], klo);
    for (; p < n_ && keys_[p] <= khi; ++p) f(p);
  }

 private:
  // First index with key >= k, galloping from the slot's last position either way.
  std::size_t seek(std::size_t& pos, std::uint64_t k) {
    std::size_t p = pos;
    if (p < n_ && keys_[p] < k) {
      std::size_t lo = p + 1, hi = p + 1, step = 1;
      while (hi < n_ && keys_[hi] < k) {
        lo = hi + 1;
        hi = lo + step;
        step <<= 1;
      }
      hi = std::min(hi, n_);
      p = static_cast<std::size_t>(std::lower_bound(keys_ + lo, keys_ + hi, k) - keys_);
    } else if (p > 0 && keys_[p - 1] >= k) {
      std::size_t hi = p - 1, lo = 0, step = 1;
      for (;;) {
        if (hi < step) {
          lo = 0;
          break;
        }
        lo = hi - step;
        if (keys_[lo] < k) {
          ++lo;
          break;
        }
        hi = lo;
        step <<= 1;
      }
      p = static_cast<std::size_t>(std::lower_bound(keys_ + lo, keys_ + hi, k) - keys_);
    }
    pos = p;
    return p;
  }

  const std::uint64_t* keys_;
  std::size_t n_;
  std::size_t pos_[9] = {};
};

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
