// owned_tally's pair counts from the ghost pairs of a build (all contacts less the ghosts') against
// its brute-force twin, a pass over every listed pair, for random lists, flags and owned masks;
// and GhostPairs::belong_to follows the list's builds.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "owned_tally.hpp"

namespace mgcd::dem::detail {
namespace {

TEST(OwnedTally, GhostPairCountsAreThoseOfEveryListedPair) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + rng() % 300;
    NeighborState nb;
    nb.builds = 1 + rng() % 50;
    const std::size_t np = rng() % 2000;
    for (std::size_t q = 0; q < np; ++q) {
      Pair pr;
      pr.i = static_cast<std::uint32_t>(rng() % n);
      pr.j = static_cast<std::uint32_t>(rng() % n);
      nb.pairs.push_back(pr);
    }
    std::vector<std::uint8_t> touched(np), owned(n);
    std::uint64_t all_contacts = 0;
    const unsigned share = static_cast<unsigned>(rng() % 5);  // 0: no owned slot, 4: all
    for (auto& o : owned) o = rng() % 4 < share ? 1 : 0;
    for (auto& t : touched) {
      t = rng() % 3 == 0 ? 1 : 0;
      all_contacts += t;
    }
    ParticleStore p;
    p.resize(n);
    const std::vector<std::uint64_t> slot(n, 0);
    const GhostPairs g = ghost_pairs(nb, owned);
    EXPECT_TRUE(g.belong_to(nb));
    const RankTally t = owned_tally(p, g, touched, all_contacts, owned, slot, 1e300);
    const std::array<std::uint64_t, 2> want = owned_pair_counts_brute(nb, touched, owned);
    ASSERT_EQ(t.listed_pairs, want[0]) << "trial " << trial;
    ASSERT_EQ(t.contacts, want[1]) << "trial " << trial;
    EXPECT_EQ(g.owned_listed + g.pairs.size(), np);
    ++nb.builds;
    EXPECT_FALSE(g.belong_to(nb));
  }
}

}  // namespace
}  // namespace mgcd::dem::detail
