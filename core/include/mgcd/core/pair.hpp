#pragma once
/// The output of every detector: overlapping pairs (i < j) with their periodic image shift.

#include <array>
#include <compare>
#include <cstdint>
#include <vector>

namespace mgcd {

/// One overlapping pair. `shift` is in whole periods, per axis: box j translated by
/// shift[k] * period(k) overlaps box i (the minimum image of j seen from i). Zero on open axes.
/// For DEM use: the branch vector is x_i - (x_j + shift * period).
struct Pair {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  std::array<std::int8_t, 3> shift{0, 0, 0};
  std::uint8_t reserved = 0;  ///< Always 0; keeps the struct 12 bytes and comparable bytewise.

  friend constexpr bool operator==(const Pair&, const Pair&) = default;
  friend constexpr auto operator<=>(const Pair&, const Pair&) = default;
};
static_assert(sizeof(Pair) == 12);

/// Pairs sorted by i, then j; each overlapping pair exactly once.
using PairList = std::vector<Pair>;

/// Sort key of a pair: (i, j) as one 64-bit integer.
[[nodiscard]] constexpr std::uint64_t pair_key(const Pair& p) noexcept {
  return (std::uint64_t{p.i} << 32) | p.j;
}

}  // namespace mgcd
