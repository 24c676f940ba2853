#pragma once
/// The 128-bit integer of the exact (fixed-point) energy sums: RankTally's public figures and
/// the sums' conversion (dem/src/fixed_point.hpp) name the one alias.

namespace mgcd::dem::detail {

__extension__ using Int128 = __int128;  // (GCC and Clang; pedantic ISO C++ has no 128-bit type)

}  // namespace mgcd::dem::detail
