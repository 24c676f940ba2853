#pragma once
/// The command-line text forms of a Domain: bounds "xmin,ymin,zmin,xmax,ymax,zmax" and periodic
/// axes "xy" (any non-empty subset of x, y, z, in any order). mgcd-boxes prints the first form
/// and mgcd-detect --domain reads it back bitwise equal.

#include <array>
#include <string>
#include <string_view>

#include "mgcd/core/domain.hpp"

namespace mgcd::io {

/// Parses six finite numbers with lo <= hi on every axis; the axes of the result are open.
/// Throws Error saying what is wrong with the text.
[[nodiscard]] Domain parse_domain_bounds(std::string_view text);
/// The bounds as parse_domain_bounds reads them, shortest round-trip numbers.
[[nodiscard]] std::string domain_bounds_string(const Domain& domain);

/// Parses periodic axes; throws Error on an unknown letter, a repeated one, or empty text.
[[nodiscard]] std::array<bool, 3> parse_axes(std::string_view text);
/// "xy" for {true, true, false}; "" when no axis is set.
[[nodiscard]] std::string axes_string(const std::array<bool, 3>& axes);

}  // namespace mgcd::io
