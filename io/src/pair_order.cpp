#include "pair_order.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "mgcd/io/error.hpp"

namespace mgcd::io::detail {
namespace {
bool key_less(const Pair& a, const Pair& b) { return pair_key(a) < pair_key(b); }

std::string describe(std::size_t k, const Pair& p) {
  return fmt::format("pair {} ({}, {})", k, p.i, p.j);
}
}  // namespace

std::span<const Pair> sorted_pairs(std::span<const Pair> pairs, std::vector<Pair>& storage) {
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (pairs[k].i >= pairs[k].j)
      throw Error(fmt::format("cannot write {}: pairs must have i < j", describe(k, pairs[k])));
  std::span<const Pair> out = pairs;
  if (!std::is_sorted(pairs.begin(), pairs.end(), key_less)) {
    storage.assign(pairs.begin(), pairs.end());
    std::sort(storage.begin(), storage.end(), key_less);
    out = storage;
  }
  for (std::size_t k = 1; k < out.size(); ++k)
    if (pair_key(out[k]) == pair_key(out[k - 1]))
      throw Error(fmt::format("cannot write {}: the pair is listed twice", describe(k, out[k])));
  return out;
}

void check_pairs_read(std::span<const Pair> pairs, std::string_view source) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pairs[k].i >= pairs[k].j)
      throw Error(fmt::format("'{}': {} does not have i < j", source, describe(k, pairs[k])));
    if (k > 0 && pair_key(pairs[k]) <= pair_key(pairs[k - 1]))
      throw Error(
          fmt::format("'{}': {} is out of order or repeated (pairs are sorted by i, "
                      "then j)",
                      source, describe(k, pairs[k])));
  }
}

}  // namespace mgcd::io::detail
