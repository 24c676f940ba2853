#include "grid/cell_hash.hpp"

#include <algorithm>

namespace mgcd::detail {

void CellHash::build(const HugeVector<std::uint64_t>& cell_keys) {
  // Load factor <= 1/2.
  int bits = 1;
  while ((std::uint64_t{1} << bits) < 2 * cell_keys.size() + 2) ++bits;
  const std::size_t size = std::size_t{1} << bits;
  mask_ = size - 1;
  shift_ = 64 - bits;
  keys_.assign(size, kEmpty);
  index_.resize(size);
  for (std::size_t c = 0; c < cell_keys.size(); ++c) {
    std::uint64_t h = slot(cell_keys[c]);
    while (keys_[h] != kEmpty) h = (h + 1) & mask_;
    keys_[h] = cell_keys[c];
    index_[h] = static_cast<std::uint32_t>(c);
  }
}

}  // namespace mgcd::detail
