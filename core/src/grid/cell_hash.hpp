#pragma once
// Hash map of a grid's non-empty cells (key -> cell index), open addressing with linear probing.
// The paper's alternative to NBS sorting ("index only the non-empty cells by a hash mapping").
// Internal to mgcd::core.

#include <cstdint>
#include <limits>
#include <vector>

#include "grid/huge_alloc.hpp"

namespace mgcd::detail {

class CellHash {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  void build(const HugeVector<std::uint64_t>& cell_keys);

  [[nodiscard]] std::uint32_t find(std::uint64_t key) const noexcept {
    std::uint64_t h = slot(key);
    for (;;) {
      const std::uint64_t k = keys_[h];
      if (k == key) return index_[h];
      if (k == kEmpty) return kNone;
      h = (h + 1) & mask_;
    }
  }
  [[nodiscard]] std::size_t bytes() const noexcept {
    return capacity_bytes(keys_) + capacity_bytes(index_);
  }

 private:
  static constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
  [[nodiscard]] std::uint64_t slot(std::uint64_t key) const noexcept {
    return (key * 0x9E3779B97F4A7C15ull) >> shift_;
  }
  HugeVector<std::uint64_t> keys_;
  HugeVector<std::uint32_t> index_;
  std::uint64_t mask_ = 0;
  int shift_ = 63;
};

}  // namespace mgcd::detail
