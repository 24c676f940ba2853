#pragma once
// The two largest values of a multiset (the rebuild test's input): dem's kick_drift and
// mgcd::dist's global reduction of it use the one definition.

namespace mgcd::dem::detail {

/// The two largest values of a multiset (0 when there are fewer, or all are below 0). Exact
/// maxima: any split into pieces joined in any order gives the same two numbers.
struct TopTwo {
  double first = 0.0;   ///< Largest.
  double second = 0.0;  ///< Second largest (== first when the largest occurs twice).

  void add(double v) noexcept {
    if (v > first) {
      second = first;
      first = v;
    } else if (v > second) {
      second = v;
    }
  }
  static TopTwo join(TopTwo a, const TopTwo& b) noexcept {
    a.add(b.first);
    a.add(b.second);
    return a;
  }
};

}  // namespace mgcd::dem::detail
