// morton_key (the renumbering's sort key): the cells it takes on each axis, the bit layout, and
// coordinates at the edge of the doubles (a fuzzed checkpoint reached NaN in the cell
// computation, and converting NaN to an integer is undefined behaviour).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "mgcd/dem/morton.hpp"

namespace mgcd::dem {
namespace {

constexpr std::uint64_t kTop = (1u << kMortonBits) - 1;

TEST(Morton, CellsAreTheFloorOfTheScaledCoordinateClampedToTheGrid) {
  EXPECT_EQ(detail::morton_cell(0.0, 0.0, 1.0), 0u);
  EXPECT_EQ(detail::morton_cell(0.5, 0.0, 1.0), 512u);
  EXPECT_EQ(detail::morton_cell(std::nextafter(0.5, 0.0), 0.0, 1.0), 511u);
  EXPECT_EQ(detail::morton_cell(1.0, 0.0, 1.0), kTop);
  EXPECT_EQ(detail::morton_cell(7.0, 0.0, 1.0), kTop);
  EXPECT_EQ(detail::morton_cell(-3.0, 0.0, 1.0), 0u);
  EXPECT_EQ(detail::morton_cell(2.5, 2.0, 2.0), 256u);
}

TEST(Morton, CoordinatesThatGiveNoNumberGoToCellZero) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(detail::morton_cell(nan, 0.0, 1.0), 0u);
  EXPECT_EQ(detail::morton_cell(inf, inf, 1.0), 0u);     // inf - inf
  EXPECT_EQ(detail::morton_cell(inf, -1.0, inf), 0u);    // inf / inf
  EXPECT_EQ(detail::morton_cell(1.0, 0.0, 0.0), kTop);   // 1 / 0 = inf
  EXPECT_EQ(detail::morton_cell(-inf, 0.0, 1.0), 0u);
  const PackingBox box{1.0, 1.0};
  const double big = std::numeric_limits<double>::max();
  EXPECT_LE(morton_key(Vec3d(big, -big, big), box, -big, morton_z_extent(-big, big)),
            (std::uint64_t{1} << (3 * kMortonBits)) - 1);
}

TEST(Morton, KeyInterleavesXYZFromTheLowBit) {
  const PackingBox box{1.0, 1.0};
  const double cell = 1.0 / 1024.0;
  EXPECT_EQ(morton_key(Vec3d(0.5 * cell, 0.5 * cell, 0.5 * cell), box, 0.0, 1.0), 0u);
  EXPECT_EQ(morton_key(Vec3d(1.5 * cell, 0.5 * cell, 0.5 * cell), box, 0.0, 1.0), 1u);
  EXPECT_EQ(morton_key(Vec3d(0.5 * cell, 1.5 * cell, 0.5 * cell), box, 0.0, 1.0), 2u);
  EXPECT_EQ(morton_key(Vec3d(0.5 * cell, 0.5 * cell, 1.5 * cell), box, 0.0, 1.0), 4u);
  EXPECT_EQ(morton_key(Vec3d(2.5 * cell, 0.5 * cell, 0.5 * cell), box, 0.0, 1.0), 8u);
  // x and y are periodic: one box length further is the same key.
  EXPECT_EQ(morton_key(Vec3d(1.25, -0.75, 0.3), box, 0.0, 1.0),
            morton_key(Vec3d(0.25, 0.25, 0.3), box, 0.0, 1.0));
}

}  // namespace
}  // namespace mgcd::dem
