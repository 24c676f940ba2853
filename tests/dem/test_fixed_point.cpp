// detail::to_int128 (the exact energy sums' conversion) against the plain cast it stands for, on
// every binade it meets: the hardware path below 2^63 in magnitude, the cast above, and the
// edges between them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "fixed_point.hpp"

namespace mgcd::dem::detail {
namespace {

TEST(FixedPoint, ToInt128IsTheCastOnEveryBinadeAndEdge) {
  std::vector<double> xs = {0.0,
                            -0.0,
                            std::numeric_limits<double>::denorm_min(),
                            0.5,
                            -0.999999,
                            1.0,
                            0x1p63,
                            -0x1p63,
                            std::nextafter(0x1p63, 0.0),
                            std::nextafter(-0x1p63, 0.0),
                            std::nextafter(0x1p63, 0x1p64),
                            std::nextafter(-0x1p63, -0x1p64),
                            0x1p126,
                            -0x1p126,
                            std::nextafter(0x1p127, 0.0)};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  for (int e = -80; e <= 126; ++e)
    for (int k = 0; k < 40; ++k) {
      const double x = std::ldexp(mantissa(rng), e);
      xs.push_back(x);
      xs.push_back(-x);
    }
  std::size_t wrong = 0;
  for (const double x : xs) {
    const Int128 want = static_cast<Int128>(x);
    const Int128 got = to_int128(x);
    if (got != want) {
      ++wrong;
      ADD_FAILURE() << "x = " << x << ": to_int128 differs from the cast";
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(xs.size(), 16000u);
}

}  // namespace
}  // namespace mgcd::dem::detail
