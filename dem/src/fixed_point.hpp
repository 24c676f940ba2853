#pragma once
// Doubles to 128-bit integers, the fixed-point unit of the exact energy sums (internal).

#include <cstdint>

#include "mgcd/dem/detail/int128.hpp"

namespace mgcd::dem::detail {

/// x truncated toward zero, as static_cast<Int128>(x), for finite |x| < 2^127. Below 2^63 in
/// magnitude (every per-particle energy of a bed) it is one hardware conversion; the cast is a
/// library call (__fixdfti) that a rank's per-particle energy sums made twice per particle and
/// step.
[[nodiscard]] inline Int128 to_int128(double x) noexcept {
  constexpr double k63 = 0x1p63;
  if (x < k63 && x > -k63) return static_cast<Int128>(static_cast<std::int64_t>(x));
  return static_cast<Int128>(x);
}

}  // namespace mgcd::dem::detail
