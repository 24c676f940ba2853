// owned_tally's pair counts from the ghost pairs of a build (all contacts less the ghosts') against
// its brute-force twin, a pass over every listed pair, for random lists, flags and owned masks;
// GhostPairs::belong_to follows the list's builds; and kick_drift's owned mask gives the two
// largest distances of the owned slots, as owned_top_two's pass does, bit for bit.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "integrator.hpp"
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

TEST(OwnedTally, KickDriftWithAnOwnedMaskMovesTheOwnedAndGivesTheirTopTwo) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const std::size_t n = 1 + rng() % 5000;
    ParticleStore p;
    p.resize(n);
    NeighborState nb;
    nb.ref_position.resize(n);
    nb.ref_radius.resize(n);
    std::vector<std::uint8_t> owned(n);
    const unsigned share = static_cast<unsigned>(rng() % 5);
    for (std::size_t k = 0; k < n; ++k) {
      p.position[k] = {u(rng), u(rng), u(rng)};
      p.velocity[k] = {u(rng), u(rng), u(rng)};
      p.force[k] = {u(rng), u(rng), u(rng)};
      p.target_radius[k] = 0.01 + 0.01 * std::abs(u(rng));
      p.radius[k] = p.target_radius[k];
      p.inv_mass[k] = p.inv_inertia[k] = 1.0;
      nb.ref_position[k] = p.position[k] + 1e-3 * Vec3d(u(rng), u(rng), u(rng));
      nb.ref_radius[k] = trial % 2 == 0 ? p.radius[k] : 0.9 * p.radius[k];  // growing or not
      owned[k] = rng() % 4 < share ? 1 : 0;
    }
    const double grow = trial % 2 == 0 ? -1.0 : 0.95;
    ParticleStore a = p, b = p;
    const TopTwo masked = kick_drift(a, 1e-3, grow, nb, owned.data());
    (void)kick_drift(b, 1e-3, grow, nb);
    const std::array<double, 2> twin = owned_top_two(b, nb, owned);
    for (std::size_t k = 0; k < n; ++k) {  // the owned moved as without a mask, the rest not
      const ParticleStore& want = owned[k] ? b : p;
      ASSERT_EQ(a.position[k], want.position[k]) << "trial " << trial << " slot " << k;
      ASSERT_EQ(a.velocity[k], want.velocity[k]) << "trial " << trial << " slot " << k;
    }
    ASSERT_EQ(masked.first, twin[0]) << "trial " << trial;
    ASSERT_EQ(masked.second, twin[1]) << "trial " << trial;
    std::vector<std::uint32_t> first{0, static_cast<std::uint32_t>(n / 3),
                                     static_cast<std::uint32_t>(n)};
    ParticleStore c = p;
    const TopTwo pieces = kick_drift(c, 1e-3, grow, nb, first, owned.data());
    ASSERT_EQ(pieces.first, twin[0]);
    ASSERT_EQ(pieces.second, twin[1]);
  }
}

}  // namespace
}  // namespace mgcd::dem::detail
