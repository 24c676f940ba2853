#include "grid/pair_sink.hpp"

#include <algorithm>

namespace mgcd::detail {

std::uint64_t PairSink::merge(PairList& out, std::size_t n_boxes) {
  std::size_t total = 0;
  std::uint64_t candidates = 0;
  workers_.for_each([&](const WorkerPairs& w) {
    total += w.count;
    candidates += w.candidates;
  });
  out.resize(total);
  std::size_t at = 0;
  workers_.for_each([&](const WorkerPairs& w) {
    std::copy(w.buf.begin(), w.buf.begin() + static_cast<std::ptrdiff_t>(w.count),
              out.begin() + static_cast<std::ptrdiff_t>(at));
    at += w.count;
  });
  const int b = bits_for(n_boxes);
  radix_sort_top_first(
      out, tmp_, 2 * b,
      [b](const Pair& p) { return (std::uint64_t{p.i} << b) | std::uint64_t{p.j}; }, radix_);
  return candidates;
}

std::size_t PairSink::bytes() const {
  std::size_t s = capacity_bytes(tmp_) + radix_.bytes();
  workers_.for_each([&](const WorkerPairs& w) { s += capacity_bytes(w.buf); });
  return s;
}

}  // namespace mgcd::detail
