// The ghost rule (ghost_rule.hpp) against the brute-force need: every rank that owns a particle
// within L_k + L_j + skin of an owned particle k gets k. Beds with a size ratio of 10 (a few big
// spheres among many small ones), with the big-sphere cap forced low, and of one size (the rule
// is the one brick shell then). At 1, 2, 3 and 4 ranks, on the auto grid and on z layers.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mgcd/dist/ghost_rule.hpp"

namespace mgcd::dist {
namespace {

struct Bed {
  PackingBox box{0.5, 0.4, 1.0};
  std::vector<Vec3d> x;
  std::vector<double> reach;
};

// n_small spheres of reach ~r and n_big of ~10 r, uniformly in the box (z up to 0.6), the
// reaches jittered by up to 20 % (speed margins); the same bed on every rank.
Bed random_bed(std::size_t n_big, std::size_t n_small, double r, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Bed b;
  for (std::size_t k = 0; k < n_big + n_small; ++k) {
    // Some centres just outside the periodic sides and below the floor: the rules wrap them.
    b.x.emplace_back(b.box.lx * (1.1 * u(rng) - 0.05), b.box.ly * (1.1 * u(rng) - 0.05),
                     0.6 * u(rng) - 0.01);
    b.reach.push_back((k < n_big ? 10.0 * r : r) * (1.0 + 0.2 * u(rng)));
  }
  return b;
}

struct Mine {
  std::vector<Vec3d> x;
  std::vector<double> reach;
  std::vector<std::size_t> whole;  // index in the bed
};

Mine owned_part(const Comm& c, const BrickGrid& g, const Bed& b) {
  Mine m;
  for (std::size_t k = 0; k < b.x.size(); ++k)
    if (g.owner(b.x[k]) == c.rank()) {
      m.x.push_back(b.x[k]);
      m.reach.push_back(b.reach[k]);
      m.whole.push_back(k);
    }
  return m;
}

std::vector<GridDims> grids(const Comm& c, const PackingBox& box) {
  return {auto_dims(box, c.size()), GridDims{1, 1, c.size()}};
}

// Every rank's targets cover the brute-force need; returns the targets sent (all ranks).
std::uint64_t check_cover(const Comm& c, const BrickGrid& g, const Bed& b, double skin,
                          std::size_t max_big, GhostRule* rule_out = nullptr) {
  const Mine m = owned_part(c, g, b);
  const GhostRule rule = make_ghost_rule(c, m.x, m.reach, skin, max_big);
  GhostTargets t;
  ghost_targets(c, g, rule, m.x, m.reach, t);
  EXPECT_EQ(t.start.size(), m.x.size() + 1);
  std::vector<int> owner(b.x.size()), want;
  for (std::size_t k = 0; k < b.x.size(); ++k) owner[k] = g.owner(b.x[k]);
  std::size_t missing = 0, unsorted = 0;
  for (std::size_t k = 0; k < m.x.size(); ++k) {
    ghost_targets_brute(g.box(), skin, m.x[k], m.reach[k], c.rank(), b.x, b.reach, owner, want);
    const auto first = t.ranks.begin() + t.start[k], last = t.ranks.begin() + t.start[k + 1];
    if (!std::is_sorted(first, last) || std::adjacent_find(first, last) != last ||
        std::find(first, last, c.rank()) != last)
      ++unsorted;
    for (int r : want)
      if (std::find(first, last, r) == last) ++missing;
  }
  EXPECT_EQ(missing, 0u) << "rank " << c.rank() << ": ranks that need a particle do not get it";
  EXPECT_EQ(unsorted, 0u) << "targets must ascend, once each, without the owner";
  if (rule_out != nullptr) *rule_out = rule;
  return c.sum(std::uint64_t{t.ranks.size()});
}

TEST(GhostRule, TargetsCoverEveryRankThatNeedsTheParticle) {
  const Comm c = Comm::world();
  for (unsigned seed : {1u, 2u, 3u}) {
    const Bed b = random_bed(40, 3000, 0.006, seed);
    const double skin = 0.002;
    for (const GridDims d : grids(c, b.box)) {
      const BrickGrid g(b.box, d);
      GhostRule rule;
      const std::uint64_t sent = check_cover(c, g, b, skin, 4096, &rule);
      EXPECT_EQ(rule.big.size(), 40u) << "the ten-times spheres are the big ones";
      EXPECT_GT(rule.cut, 0.006);
      EXPECT_LT(rule.cut, 0.06);
      // Against the one brick shell L_k + max L + skin: fewer ghosts (where there are several
      // ranks to send to).
      std::uint64_t one_shell = 0;
      const Mine m = owned_part(c, g, b);
      std::vector<int> r;
      double largest = 0.0;
      for (double v : b.reach) largest = std::max(largest, v);
      for (std::size_t k = 0; k < m.x.size(); ++k) {
        g.ghost_ranks(m.x[k], (m.reach[k] + largest + skin) * (1.0 + 1e-9), r);
        one_shell += r.size();
      }
      one_shell = c.sum(one_shell);
      if (c.size() > 1) {
        EXPECT_GT(sent, 0u);
        EXPECT_LT(2 * sent, one_shell) << "seed " << seed;
      }
    }
  }
}

TEST(GhostRule, AFewBigSpheresAtMostAndStillACover) {
  const Comm c = Comm::world();
  const Bed b = random_bed(40, 3000, 0.006, 4);
  for (const GridDims d : grids(c, b.box)) {
    const BrickGrid g(b.box, d);
    GhostRule rule;
    (void)check_cover(c, g, b, 0.002, 10, &rule);
    EXPECT_LE(rule.big.size(), 10u);
    EXPECT_GT(rule.cut, 0.06) << "the cap raises the cut among the big spheres' reaches";
  }
}

TEST(GhostRule, OneSizeIsTheOneBrickShell) {
  const Comm c = Comm::world();
  const Bed b = random_bed(0, 3000, 0.01, 5);
  const double skin = 0.002;
  for (const GridDims d : grids(c, b.box)) {
    const BrickGrid g(b.box, d);
    GhostRule rule;
    (void)check_cover(c, g, b, skin, 4096, &rule);
    EXPECT_TRUE(rule.big.empty());
    double largest = 0.0;
    for (double v : b.reach) largest = std::max(largest, v);
    EXPECT_EQ(rule.cut, largest);
    const Mine m = owned_part(c, g, b);
    GhostTargets t;
    ghost_targets(c, g, rule, m.x, m.reach, t);
    std::vector<int> r;
    std::size_t differ = 0;
    for (std::size_t k = 0; k < m.x.size(); ++k) {
      g.ghost_ranks(m.x[k], (m.reach[k] + largest + skin) * (1.0 + 1e-9), r);
      differ += std::equal(r.begin(), r.end(), t.ranks.begin() + t.start[k],
                           t.ranks.begin() + t.start[k + 1])
                    ? 0
                    : 1;
    }
    EXPECT_EQ(differ, 0u);
  }
}

TEST(GhostRule, NoParticlesAnywhere) {
  const Comm c = Comm::world();
  const BrickGrid g(PackingBox{1.0, 1.0, 1.0}, auto_dims(PackingBox{1.0, 1.0, 1.0}, c.size()));
  const GhostRule rule = make_ghost_rule(c, {}, {}, 0.001);
  EXPECT_TRUE(rule.big.empty());
  GhostTargets t;
  ghost_targets(c, g, rule, {}, {}, t);
  EXPECT_EQ(t.start.size(), 1u);
  EXPECT_TRUE(t.ranks.empty());
}

}  // namespace
}  // namespace mgcd::dist
