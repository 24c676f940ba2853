// balanced_cuts (dist/src/balance.cpp): even times leave the cuts, a slow slab is narrowed by
// the linear model (exactly, with step 1), the step damps, no slab gets below the minimum
// width, and no measured time leaves the cuts alone.
#include <gtest/gtest.h>

#include <vector>

#include "mgcd/dist/balance.hpp"

namespace mgcd::dist {
namespace {

TEST(Balance, EvenTimesKeepTheCuts) {
  const std::vector<double> cuts{0.0, 1.0, 2.0, 3.0};
  EXPECT_EQ(balanced_cuts(cuts, std::vector<double>{2.0, 2.0, 2.0}, 1.0, 0.25), cuts);
  EXPECT_EQ(balanced_cuts(cuts, std::vector<double>{0.0, 0.0, 0.0}, 1.0, 0.25), cuts);
  const std::vector<double> one{0.0, 5.0};
  EXPECT_EQ(balanced_cuts(one, std::vector<double>{7.0}, 1.0, 0.25), one);
}

TEST(Balance, ASlowSlabIsNarrowedByTheLinearModel) {
  const std::vector<double> cuts{0.0, 0.5, 1.0};
  // Slab 0 took 3 s, slab 1 1 s: half the total (2 s) is reached 2/3 into slab 0.
  std::vector<double> got = balanced_cuts(cuts, std::vector<double>{3.0, 1.0}, 1.0, 0.25);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_DOUBLE_EQ(got[1], 1.0 / 3.0);
  EXPECT_EQ(got.front(), 0.0);
  EXPECT_EQ(got.back(), 1.0);
  got = balanced_cuts(cuts, std::vector<double>{3.0, 1.0}, 0.5, 0.25);  // half the way
  EXPECT_DOUBLE_EQ(got[1], 0.5 + 0.5 * (1.0 / 3.0 - 0.5));
  // The other way round, and three slabs: 1, 1, 4 s over even thirds of 3 m.
  got = balanced_cuts(std::vector<double>{0.0, 1.0, 2.0, 3.0}, std::vector<double>{1.0, 1.0, 4.0},
                      1.0, 0.1);
  EXPECT_DOUBLE_EQ(got[1], 2.0);        // 2 s of 6 at the end of slab 1
  EXPECT_DOUBLE_EQ(got[2], 2.0 + 0.5);  // 4 s of 6: half-way through slab 2 (2 of its 4 s)
}

TEST(Balance, NoSlabBelowTheMinimumWidth) {
  const std::vector<double> cuts{0.0, 1.0, 2.0, 3.0, 4.0};
  const std::vector<double> got =
      balanced_cuts(cuts, std::vector<double>{100.0, 1.0, 1.0, 1.0}, 1.0, 0.25);
  for (std::size_t k = 0; k + 1 < got.size(); ++k) EXPECT_GE(got[k + 1] - got[k], 0.25 - 1e-12);
  EXPECT_LT(got[1], 1.0);  // still narrowed
  EXPECT_EQ(got.back(), 4.0);
}

}  // namespace
}  // namespace mgcd::dist
