// The global decisions and the renumbering at any rank count, against the one-process values:
// the two largest d_k, the margins' quantile speed, the ghost rule's quantile bounds, and dem's
// Morton renumbering.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mgcd/dem/simulation.hpp"
#include "mgcd/dist/brick_grid.hpp"
#include "mgcd/dist/global_decisions.hpp"
#include "mgcd/dist/global_order.hpp"
#include "reorder.hpp"  // dem's one-process renumbering (internal), the reference
#include "../common/dem_scenes.hpp"

namespace mgcd::dist {
namespace {

// Values every rank can make, dealt out to the ranks in blocks of uneven size (rank 0 may
// hold nothing).
std::vector<double> deal(const std::vector<double>& all, const Comm& c) {
  const std::size_t n = all.size(), r = static_cast<std::size_t>(c.rank());
  const std::size_t s = static_cast<std::size_t>(c.size());
  auto cut = [&](std::size_t k) { return k == 0 ? 0 : k == s ? n : n * k * k / (s * s); };
  return {all.begin() + static_cast<std::ptrdiff_t>(cut(r)),
          all.begin() + static_cast<std::ptrdiff_t>(cut(r + 1))};
}

std::vector<double> speeds(std::size_t n, std::uint64_t seed, bool ties) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> e(3.0);
  std::vector<double> v(n);
  for (double& x : v) x = ties ? std::floor(e(rng) * 4.0) / 4.0 : e(rng);
  return v;
}

TEST(GlobalDecisions, TopTwoIsTheOneProcessTopTwo) {
  const Comm c = Comm::world();
  for (const bool ties : {false, true}) {
    const std::vector<double> all = speeds(5000, 7, ties);
    TopTwo one, mine;
    for (double v : all) one.add(v);
    for (double v : deal(all, c)) mine.add(v);
    const TopTwo got = global_top_two(c, mine);
    EXPECT_EQ(got.first, one.first);
    EXPECT_EQ(got.second, one.second);
  }
}

TEST(GlobalDecisions, KthSmallestIsExact) {
  const Comm c = Comm::world();
  for (const bool ties : {false, true}) {
    std::vector<double> all = speeds(20000, 11, ties);
    const std::vector<double> mine = deal(all, c);
    for (const double q : {0.0, 0.5, 0.9, 0.999, 1.0}) {
      const std::uint64_t k = quantile_rank(q, all.size());
      const double got = global_kth_smallest(c, mine, k);
      std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
      EXPECT_EQ(got, all[k]) << "q " << q << (ties ? " with ties" : "");
    }
  }
  const std::vector<double> zeros(100, 0.0);
  EXPECT_EQ(global_kth_smallest(c, deal(zeros, c), 90), 0.0);
}

TEST(GlobalDecisions, KthBoundsLieJustAboveTheOrderStatistics) {
  const Comm c = Comm::world();
  for (const bool ties : {false, true}) {
    std::vector<double> all = speeds(20000, 13, ties);
    // A heavy tie that an exact median would gather whole (one size, no margin).
    for (std::size_t k = 0; k < all.size(); k += 3) all[k] = 0.4;
    const double max = *std::max_element(all.begin(), all.end());
    std::vector<std::uint64_t> ks;
    for (const double q : {0.0, 0.3, 0.5, 0.9, 0.999, 1.0}) ks.push_back(quantile_rank(q, all.size()));
    const std::vector<double> got = global_kth_bounds(c, deal(all, c), max, ks);
    ASSERT_EQ(got.size(), ks.size());
    for (std::size_t q = 0; q < ks.size(); ++q) {
      std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(ks[q]), all.end());
      const double want = all[ks[q]];
      EXPECT_GE(got[q], want) << "k " << ks[q];
      EXPECT_LE(got[q], want + max / 1024 * (1.0 + 1e-9)) << "k " << ks[q];
      // Every value above the bound lies above the k-th smallest: at most n - 1 - k of them.
      const auto above = std::count_if(all.begin(), all.end(), [&](double v) { return v > got[q]; });
      EXPECT_LE(static_cast<std::uint64_t>(above), all.size() - 1 - ks[q]);
    }
    const std::vector<std::uint64_t> top{all.size() - 1};
    EXPECT_EQ(global_kth_bounds(c, deal(all, c), max, top).front(), max);
  }
  const std::vector<double> zeros(100, 0.0);
  const std::vector<std::uint64_t> k90{90};
  EXPECT_EQ(global_kth_bounds(c, deal(zeros, c), 0.0, k90).front(), 0.0);
}

TEST(GlobalOrder, RenumberingIsTheOneProcessRenumbering) {
  const Comm c = Comm::world();
  dem::InitialState s = testing::moving_binary_bed(60, 0.04, 1500, 0.01, 3, 4);
  // Some centres outside the box in x, y (they are wrapped only at a build) and ties in key.
  for (std::size_t k = 0; k < s.position.size(); k += 7) s.position[k].x() += s.box.lx;
  for (std::size_t k = 1; k < s.position.size(); k += 50) s.position[k] = s.position[k - 1];
  const std::size_t n = s.position.size();

  // One process: dem's renumbering; slot k then holds the particle of old slot order[k].
  dem::ParticleStore p;
  p.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    p.position[k] = s.position[k];
    p.id[k] = k;
  }
  dem::NeighborState nb;
  std::vector<dem::Vec3d> wall(n, dem::Vec3d::Zero());
  dem::detail::ReorderScratch scratch;
  mgcd::PairList spare_pairs;
  std::vector<dem::Vec3d> spare_history;
  dem::detail::reorder_particles(p, nb, wall, s.box, scratch, {spare_pairs, spare_history});

  // Distributed: each rank renumbers the particles its brick owns.
  const BrickGrid g(s.box, auto_dims(s.box, c.size()));
  std::vector<dem::Vec3d> x;
  std::vector<std::uint64_t> old_slot, new_slot;
  for (std::size_t k = 0; k < n; ++k)
    if (g.owner(s.position[k]) == c.rank()) {
      x.push_back(s.position[k]);
      old_slot.push_back(k);
    }
  // (No list here: the frame's weights are the particles'; the runs' tests cover the pairs'.)
  dem::ParticleStore mine;
  mine.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) mine.position[k] = x[k];
  const std::vector<std::uint8_t> owned(x.size(), 1);
  const dem::MortonFrame frame = global_frame(c, mine, s.box, {}, old_slot, owned);
  global_renumber(c, s.box, frame, x, old_slot, new_slot);
  std::size_t wrong = 0;
  for (std::size_t k = 0; k < x.size(); ++k) wrong += p.id[new_slot[k]] != old_slot[k] ? 1 : 0;
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(c.sum(std::uint64_t{x.size()}), n);
}

}  // namespace
}  // namespace mgcd::dist
