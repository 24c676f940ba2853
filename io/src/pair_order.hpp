#pragma once
// Internal: the pair writers' contract (sorted by i then j, i < j, no repeats).

#include <span>
#include <string_view>
#include <vector>

#include "mgcd/core/pair.hpp"

namespace mgcd::io::detail {

/// `pairs` itself when already sorted by (i, j), else a sorted copy held in `storage`. Throws
/// Error naming the first pair with i >= j, or a repeated pair.
[[nodiscard]] std::span<const Pair> sorted_pairs(std::span<const Pair> pairs,
                                                 std::vector<Pair>& storage);

/// Throws Error "source: ..." unless `pairs` (as read from a file) is sorted with i < j and
/// holds no repeats.
void check_pairs_read(std::span<const Pair> pairs, std::string_view source);

}  // namespace mgcd::io::detail
