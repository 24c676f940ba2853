// The renumbering's split Morton curve (morton_split.hpp): the cell where the estimated work is
// halved, the key's two parts, the weights of a state and of ranks' pieces of it, and what the
// renumbering does with them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "mgcd/dem/measures.hpp"
#include "mgcd/dem/morton_split.hpp"
#include "mgcd/dem/simulation.hpp"
#include "reorder.hpp"

namespace mgcd::dem {
namespace {

TEST(MortonSplit, TheSplitIsTheCellNearestHalfTheWeight) {
  std::vector<std::uint64_t> w(kZCells, 1);
  EXPECT_EQ(balanced_split(w), kZCells / 2);
  std::fill(w.begin(), w.end(), 0);
  w[10] = 5;
  w[700] = 3;
  EXPECT_EQ(balanced_split(w), 11u);  // 5 of 8 below it: the nearest half comes
  w[700] = 6;
  EXPECT_EQ(balanced_split(w), 11u);  // 5 of 11
  w[10] = 1;
  EXPECT_EQ(balanced_split(w), 11u);  // 1 of 7 (0 or 7 elsewhere)
  w[10] = 0;
  EXPECT_EQ(balanced_split(w), 1u);  // 0 or 6 of 6: a tie, the lowest cell
  w.assign(kZCells, 0);
  w[0] = 1;
  w[kZCells - 1] = 1;
  EXPECT_EQ(balanced_split(w), 1u);  // exactly half from cell 1 on
  EXPECT_EQ(balanced_split(std::vector<std::uint64_t>(kZCells, 0)), 1u);
}

TEST(MortonSplit, EveryLowerKeyComesBeforeEveryUpperKeyEachWithItsOwnCurve) {
  const PackingBox box{1.0, 1.0};
  const MortonFrame f{0.0, 2.0, 256};  // split at z = 0.5
  const Vec3d low(0.9, 0.9, 0.49), high(0.01, 0.01, 0.51);
  EXPECT_LT(split_morton_key(low, box, f), split_morton_key(high, box, f));
  // Each part spans its own z range with the full grid.
  EXPECT_EQ(split_morton_key(low, box, f), morton_key(low, box, 0.0, 0.5));
  EXPECT_EQ(split_morton_key(high, box, f),
            (std::uint64_t{1} << (3 * kMortonBits)) | morton_key(high, box, 0.5, 1.5));
  // The part is decided by the cell, as the weights are.
  const Vec3d at(0.3, 0.3, 0.5);
  EXPECT_EQ(z_cell(at.z(), f), 256u);
  EXPECT_EQ(split_morton_key(at, box, f) >> (3 * kMortonBits), 1u);
}

TEST(MortonSplit, WeightsCountParticlesListedAndTouchingPairsAtTheLowerEnd) {
  ParticleStore p;
  p.resize(3);
  p.position = {Vec3d(0.5, 0.5, 0.1), Vec3d(0.5, 0.5, 0.15), Vec3d(0.5, 0.5, 0.9)};
  p.radius = {0.03, 0.03, 0.03};
  const PackingBox box{1.0, 1.0};
  const MortonFrame f{0.0, 1.0, kZCells / 2};
  const std::vector<Pair> pairs = {Pair{0, 1}, Pair{1, 2}};  // 0-1 touch, 1-2 do not
  std::vector<std::uint64_t> w;
  add_split_weights(p, box, pairs, f, {}, nullptr, w);
  ASSERT_EQ(w.size(), kZCells);
  EXPECT_EQ(w[z_cell(0.1, f)], kParticleWeight + 1 + kTouchingWeight);
  EXPECT_EQ(w[z_cell(0.15, f)], kParticleWeight + 1);
  EXPECT_EQ(w[z_cell(0.9, f)], kParticleWeight);
  EXPECT_EQ(std::accumulate(w.begin(), w.end(), std::uint64_t{0}),
            3 * kParticleWeight + 2 + kTouchingWeight);
  // A rank's piece: particle 1 (global slot 0) owned here, 0 (global slot 1) a ghost: pair 0-1
  // counts at its lower global end, 1, owned; pair 1-2 at 1 too (2 is a ghost, not counted).
  std::vector<std::uint64_t> r;
  const std::vector<std::uint64_t> global = {1, 0, 2};
  const std::vector<std::uint8_t> owned = {0, 1, 0};
  add_split_weights(p, box, pairs, f, global, owned.data(), r);
  EXPECT_EQ(r[z_cell(0.15, f)], kParticleWeight + 2 + kTouchingWeight);
  EXPECT_EQ(std::accumulate(r.begin(), r.end(), std::uint64_t{0}),
            kParticleWeight + 2 + kTouchingWeight);
}

TEST(MortonSplit, TheRenumberingPutsTheLowerPartFirstWithHalfTheEstimatedWork) {
  // A bed dense low (touching spheres on a lattice) and loose high (apart): a tenth of the
  // particles, and much less of the work, in the upper half of the z range.
  InitialState init;
  init.box = PackingBox{0.4, 0.4, 1.0};
  const double r = 0.02, tight = 2.0 * r * 0.999, loose = 3.0 * r;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i)
        init.position.emplace_back(r + i * tight, r + j * tight, r + k * tight);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i)
        init.position.emplace_back(r + i * loose, r + j * loose, 0.45 + k * loose);
  init.radius.assign(init.position.size(), r);
  DemParams params;
  params.growing_steps = 0;
  params.total_steps = 100;
  const Simulation sim(params, init, SimulationOptions{});
  SimulationState s = sim.state();
  ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  // The frame and split the renumbering will take (from the list as it is before it).
  double lo = p.position[0].z(), hi = lo;
  for (const Vec3d& x : p.position) {
    lo = std::min(lo, x.z());
    hi = std::max(hi, x.z());
  }
  MortonFrame f{lo, morton_z_extent(lo, hi)};
  std::vector<std::uint64_t> w;
  add_split_weights(p, s.box, s.neighbors.pairs, f, {}, nullptr, w);
  f.split = balanced_split(w);
  const std::uint64_t total = std::accumulate(w.begin(), w.end(), std::uint64_t{0});
  const std::uint64_t below = std::accumulate(w.begin(), w.begin() + f.split, std::uint64_t{0});
  // Half the work, to within the cell at the split (here a layer of the lattice: a cell's
  // weight can only go to one side).
  const std::uint64_t heaviest = *std::max_element(w.begin(), w.end());
  EXPECT_LE(std::abs(2.0 * static_cast<double>(below) - static_cast<double>(total)),
            static_cast<double>(heaviest));
  // The plain curve's first split (the middle of the z range) is elsewhere in this bed: the
  // estimated work below it is not half.
  const std::uint64_t below_middle =
      std::accumulate(w.begin(), w.begin() + kZCells / 2, std::uint64_t{0});
  EXPECT_GT(std::abs(static_cast<double>(below_middle) / static_cast<double>(total) - 0.5), 0.05);

  detail::ReorderScratch scratch;
  PairList spare_pairs;
  std::vector<Vec3d> spare_history;
  detail::reorder_particles(p, s.neighbors, s.wall_history, s.box, scratch,
                            {spare_pairs, spare_history});
  // The lower part's particles hold the first slots, each part in its own curve's order.
  std::size_t first_upper = 0;
  while (first_upper < n && z_cell(p.position[first_upper].z(), f) < f.split) ++first_upper;
  EXPECT_GT(first_upper, 0u);
  EXPECT_LT(first_upper, n);
  std::size_t out_of_place = 0, out_of_order = 0;
  for (std::size_t k = first_upper; k < n; ++k)
    out_of_place += z_cell(p.position[k].z(), f) < f.split ? 1 : 0;
  for (std::size_t k = 1; k < n; ++k)
    out_of_order += split_morton_key(p.position[k - 1], s.box, f) >
                            split_morton_key(p.position[k], s.box, f)
                        ? 1
                        : 0;
  EXPECT_EQ(out_of_place, 0u);
  EXPECT_EQ(out_of_order, 0u);
}

}  // namespace
}  // namespace mgcd::dem
