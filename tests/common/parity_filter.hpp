#pragma once
// A PairFilter for the tests: keeps the pairs whose i + j has the given parity (a property of
// the pair alone, as the contract asks, true of about half of any run).
#include <cstddef>
#include <span>

#include "mgcd/core/pair_filter.hpp"

namespace mgcd::testing {

class ParityFilter final : public PairFilter {
 public:
  explicit ParityFilter(unsigned parity) : parity_(parity) {}
  [[nodiscard]] bool kept(const Pair& p) const { return (p.i + p.j) % 2 == parity_; }
  std::size_t keep(std::span<Pair> pairs) const override {
    std::size_t k = 0;
    for (const Pair& p : pairs)
      if (kept(p)) pairs[k++] = p;
    return k;
  }

 private:
  unsigned parity_;
};

}  // namespace mgcd::testing
