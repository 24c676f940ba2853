// The brick grid: parsing, the auto choice, ownership, and ghost_ranks against its brute-force
// twin (periodic seams, the open z ends, shells wider than several bricks).
#include <gtest/gtest.h>

#include <random>

#include "mgcd/dist/brick_grid.hpp"

namespace mgcd::dist {
namespace {

TEST(BrickGrid, ParsesDecompositions) {
  std::string e;
  EXPECT_EQ(parse_decomposition("2x3x1", e), (GridDims{2, 3, 1}));
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(parse_decomposition("auto", e), (GridDims{0, 0, 0}));
  EXPECT_TRUE(e.empty());
  for (const char* bad : {"2x3", "0x1x1", "2x2x2x2", "ax1x1", "2x-1x1", "", "2x2x1 "}) {
    EXPECT_EQ(parse_decomposition(bad, e), (GridDims{0, 0, 0})) << bad;
    EXPECT_NE(e.find("PxQxR"), std::string::npos) << bad;
  }
}

TEST(BrickGrid, AutoPicksColumnsWithTheLeastCutArea) {
  const PackingBox square{1.0, 1.0, 2.0};
  EXPECT_EQ(auto_dims(square, 1), (GridDims{1, 1, 1}));
  EXPECT_EQ(auto_dims(square, 2), (GridDims{2, 1, 1}));
  EXPECT_EQ(auto_dims(square, 3), (GridDims{3, 1, 1}));
  EXPECT_EQ(auto_dims(square, 4), (GridDims{4, 1, 1}));  // 4 cuts = 2 + 2: ties to the larger P
  EXPECT_EQ(auto_dims(square, 6), (GridDims{3, 2, 1}));
  const PackingBox long_x{4.0, 1.0, 1.0};
  EXPECT_EQ(auto_dims(long_x, 4), (GridDims{4, 1, 1}));  // 4 cuts of 1 beat 2 x 1 + 2 x 4
}

TEST(BrickGrid, OwnerIsTheBrickOfTheWrappedCentre) {
  const BrickGrid g({1.0, 2.0, 3.0}, {2, 2, 3});
  EXPECT_EQ(g.owner({0.25, 0.5, 0.5}), 0);
  EXPECT_EQ(g.owner({0.75, 0.5, 0.5}), 1);
  EXPECT_EQ(g.owner({0.25, 1.5, 0.5}), 2);
  EXPECT_EQ(g.owner({0.25, 0.5, 2.5}), 8);
  EXPECT_EQ(g.owner({1.25, 0.5, 0.5}), 0);    // x wraps
  EXPECT_EQ(g.owner({-0.25, -0.5, 0.5}), 3);  // x, y wrap
  EXPECT_EQ(g.owner({0.25, 0.5, -7.0}), 0);   // below the floor: the bottom layer
  EXPECT_EQ(g.owner({0.25, 0.5, 99.0}), 8);   // above the box (open top): the top layer
  for (int r = 0; r < g.ranks(); ++r) EXPECT_EQ(g.rank_of(g.brick_of_rank(r)), r);
}

TEST(BrickGrid, GhostsCrossThePeriodicSeam) {
  const BrickGrid g({1.0, 1.0, 2.0}, {2, 1, 1});
  std::vector<int> r;
  g.ghost_ranks({0.01, 0.5, 0.5}, 0.05, r);  // near x = 0: rank 1's brick [0.5, 1) through it
  EXPECT_EQ(r, std::vector<int>{1});
  g.ghost_ranks({0.99, 0.5, 0.5}, 0.05, r);
  EXPECT_EQ(r, std::vector<int>{0});
  g.ghost_ranks({0.25, 0.5, 0.5}, 0.05, r);  // in the middle of rank 0's brick
  EXPECT_TRUE(r.empty());
  // A big sphere's shell spans every brick of a fine grid.
  const BrickGrid fine({1.0, 1.0, 2.0}, {4, 4, 2});
  fine.ghost_ranks({0.5, 0.5, 1.0}, 2.0, r);
  EXPECT_EQ(r.size(), 31u);
}

TEST(BrickGrid, GhostRanksEqualTheBruteForceTwin) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  std::vector<int> fast, brute;
  for (const GridDims d : {GridDims{1, 1, 1}, GridDims{2, 1, 1}, GridDims{3, 1, 1},
                           GridDims{2, 2, 1}, GridDims{4, 3, 2}, GridDims{1, 5, 3}}) {
    const PackingBox box{1.0, 1.5, 2.0};
    const BrickGrid g(box, d);
    std::size_t ghosts = 0;
    for (const double w : {0.01, 0.1, 0.3, 0.7, 2.5}) {
      for (int t = 0; t < 2000; ++t) {
        const Vec3d x{u(rng) * box.lx, u(rng) * box.ly, u(rng) * box.height};
        g.ghost_ranks(x, w, fast);
        g.ghost_ranks_brute(x, w, brute);
        ASSERT_EQ(fast, brute) << "dims " << d[0] << "x" << d[1] << "x" << d[2] << " w " << w
                               << " at " << x.transpose();
        ghosts += fast.size();
      }
    }
    if (g.ranks() > 1) {
      EXPECT_GT(ghosts, 0u);
    }
  }
}

// Moved cuts (a balancer's): ownership follows them, the distance to the own brick is 0, and
// ghost_ranks equals its brute-force twin on uneven bricks; bad cuts are refused.
TEST(BrickGrid, MovedCutsKeepOwnershipAndGhostsExact) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  const PackingBox box{1.0, 1.5, 2.0};
  BrickGrid g(box, {3, 2, 2});
  g.set_cuts(0, {0.0, 0.1, 0.75, 1.0});
  g.set_cuts(1, {0.0, 1.2, 1.5});
  g.set_cuts(2, {0.0, 0.3, 2.0});
  EXPECT_EQ(g.owner({0.05, 0.5, 0.1}), 0);
  EXPECT_EQ(g.owner({0.5, 0.5, 0.1}), 1);
  EXPECT_EQ(g.owner({0.8, 1.3, 0.1}), 2 + 3);
  EXPECT_EQ(g.owner({0.5, 0.5, 0.31}), 1 + 6);
  EXPECT_EQ(g.owner({1.05, 0.5, -1.0}), 0);  // wraps to x = 0.05; below the floor
  std::vector<int> fast, brute;
  for (const double w : {0.01, 0.05, 0.3, 0.9}) {
    for (int t = 0; t < 3000; ++t) {
      const Vec3d x{u(rng) * box.lx, u(rng) * box.ly, u(rng) * box.height};
      EXPECT_EQ(g.distance(x, g.owner(x)), 0.0);
      g.ghost_ranks(x, w, fast);
      g.ghost_ranks_brute(x, w, brute);
      ASSERT_EQ(fast, brute) << "w " << w << " at " << x.transpose();
    }
  }
  EXPECT_THROW(g.set_cuts(0, {0.0, 0.5, 1.0}), std::invalid_argument);       // one too few
  EXPECT_THROW(g.set_cuts(0, {0.0, 0.6, 0.5, 1.0}), std::invalid_argument);  // not increasing
  EXPECT_THROW(g.set_cuts(1, {0.1, 0.7, 1.5}), std::invalid_argument);       // not from 0
}

}  // namespace
}  // namespace mgcd::dist
