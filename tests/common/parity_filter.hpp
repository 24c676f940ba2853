#pragma once
// PairFilters for the tests: KeepIf makes one from a test of a single pair; ParityFilter keeps
// the pairs whose i + j has the given parity (a property of the pair alone, as the contract
// asks, true of about half of any run).
#include <cstddef>
#include <span>

#include "mgcd/core/pair_filter.hpp"

namespace mgcd::testing {

/// A PairFilter from a test of one pair (Derived::kept): keeps, in order, the pairs it accepts.
template <class Derived>
class KeepIf : public PairFilter {
 public:
  std::size_t keep(std::span<Pair> pairs) const final {
    const Derived& self = static_cast<const Derived&>(*this);
    std::size_t k = 0;
    for (const Pair& p : pairs)
      if (self.kept(p)) pairs[k++] = p;
    return k;
  }
};

class ParityFilter final : public KeepIf<ParityFilter> {
 public:
  explicit ParityFilter(unsigned parity) : parity_(parity) {}
  [[nodiscard]] bool kept(const Pair& p) const { return (p.i + p.j) % 2 == parity_; }

 private:
  unsigned parity_;
};

}  // namespace mgcd::testing
