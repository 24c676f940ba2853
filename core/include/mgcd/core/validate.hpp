#pragma once
/// Input checks shared by every detector: run once per call, before any binning.

#include <span>
#include <string>

#include "mgcd/core/assert.hpp"
#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"
#include "mgcd/core/status.hpp"

namespace mgcd {

/// Largest |shift| a box may need on a periodic axis (|wrap| of its centre, in periods). The
/// pair shift is the difference of two wraps plus one cell step, and must fit in an int8.
inline constexpr int kMaxWrap = 63;

/// Largest |coordinate| of a box or of a periodic axis' bounds: 2^500 (about 3.3e150), so that
/// every difference, extent and cell count the grids form stays finite (beyond it a box side or
/// the boxes' span overflowed to infinity and the cell arithmetic to NaN).
inline constexpr double kMaxCoordinate = 0x1p500;

/// Checks the domain, then every box: finite coordinates within kMaxCoordinate, lo <= hi on
/// every axis, on periodic
/// axes shorter than half the period and centred within kMaxWrap periods of the domain. Returns
/// the first problem found, naming the lowest bad box index (the same for any thread count).
[[nodiscard]] Status validate_input(std::span<const Aabb> boxes, const Domain& domain);

/// What a detector's output must be: pairs sorted by (i, j) without repeats, i < j < boxes.size(),
/// a zero shift on open axes, and each pair's boxes overlapping with box j moved by shift x
/// period (the library's one box test). Returns "" or the first problem, naming the pair. O(P);
/// it cannot see a missing pair (the tests compare with BruteForce for that).
[[nodiscard]] std::string check_output(std::span<const Aabb> boxes, const Domain& domain,
                                       const PairList& pairs);

namespace detail {
/// After every successful detect() of a build with MGCD_VALIDATE: check_output, and the assert
/// handler (assert.hpp) on a problem. Nothing otherwise.
inline void validate_output([[maybe_unused]] std::span<const Aabb> boxes,
                            [[maybe_unused]] const Domain& domain,
                            [[maybe_unused]] const PairList& pairs) {
#if MGCD_VALIDATE
  if (std::string e = check_output(boxes, domain, pairs); !e.empty())
    assert_failed("check_output(boxes, domain, pairs).empty()", e, __FILE__, __LINE__);
#endif
}
}  // namespace detail

}  // namespace mgcd
