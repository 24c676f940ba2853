#pragma once
/// Input checks shared by every detector: run once per call, before any binning.

#include <span>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"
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

}  // namespace mgcd
