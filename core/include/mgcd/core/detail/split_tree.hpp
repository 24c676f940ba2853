#pragma once
/// The one splitting rule of parallel.hpp's non-TBB backends: halve [lo, hi) until a piece is
/// at most `grain` long — the pieces (and the join tree) oneTBB's simple partitioner makes, so
/// every backend cuts a range the same way for any thread count.

#include <cstddef>
#include <utility>

namespace mgcd::par::detail {

/// Calls leaf(b, e) on each piece, left to right.
template <class Leaf>
void for_each_piece(std::size_t lo, std::size_t hi, std::size_t grain, Leaf& leaf) {
  if (hi - lo > grain) {
    const std::size_t m = lo + (hi - lo) / 2;
    for_each_piece(lo, m, grain, leaf);
    for_each_piece(m, hi, grain, leaf);
  } else {
    leaf(lo, hi);
  }
}

/// leaf(b, e) -> T on each piece, left to right, joined as join(left, right) up the tree.
template <class T, class Leaf, class Join>
T reduce_tree(std::size_t lo, std::size_t hi, std::size_t grain, Leaf& leaf, Join& join) {
  if (hi - lo > grain) {
    const std::size_t m = lo + (hi - lo) / 2;
    T left = reduce_tree<T>(lo, m, grain, leaf, join);
    T right = reduce_tree<T>(m, hi, grain, leaf, join);
    return join(std::move(left), std::move(right));
  }
  return leaf(lo, hi);
}

}  // namespace mgcd::par::detail
