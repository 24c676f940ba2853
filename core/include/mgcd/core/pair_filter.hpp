#pragma once
/// A narrow phase that runs inside a detector call (Detector::detect_filtered): the caller's
/// test of a box pair (spheres within reach, say), applied to the pairs found before they are
/// sorted, so that a detector sorts and returns only the pairs the caller keeps.
///
/// Threading contract: `keep` is called from several threads at once, each call on its own
/// run of pairs (every found pair is in exactly one run). Whether a pair is kept must depend on
/// the pair alone (its ids and shift), not on the run or the call: the output is then the same
/// for any thread count. The runs' order and lengths are unspecified.

#include <cstddef>
#include <span>

#include "mgcd/core/pair.hpp"

namespace mgcd {

class PairFilter {
 public:
  virtual ~PairFilter() = default;
  /// Moves the pairs of `pairs` that are kept to its front, in their order, and returns how
  /// many there are. What lies after them is unspecified.
  [[nodiscard]] virtual std::size_t keep(std::span<Pair> pairs) const = 0;
};

}  // namespace mgcd
