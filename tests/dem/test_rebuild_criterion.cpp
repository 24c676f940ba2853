// The neighbour list's rebuild test (RebuildTest): the exact bound (the two largest
// displacements sum to more than the skin) never misses a contact, checked against an
// all-pairs distance test at every step, and it builds less often than the half-skin test
// when a few particles move fast.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "fixtures.hpp"

namespace mgcd::dem {
namespace {

using testing::Ball;

Vec3d min_image(const Vec3d& a, const Vec3d& b, const PackingBox& box) {
  Vec3d d = a - b;
  d.x() -= box.lx * std::round(d.x() / box.lx);
  d.y() -= box.ly * std::round(d.y() / box.ly);
  return d;
}

struct Checked {
  std::uint64_t builds = 0;      ///< Builds during the run (the first one not counted).
  std::uint64_t touching = 0;    ///< Touching pairs seen, summed over the steps.
  std::set<std::uint64_t> ever;  ///< Pairs (by id) that touched at some step.
};

// Steps the run and checks after every step that every touching pair (all pairs, minimum
// image) is in the list and that the step counted exactly those contacts.
Checked run_checked(Simulation& sim, int steps) {
  Checked c;
  const std::uint64_t b0 = sim.rebuilds();
  for (int s = 0; s < steps; ++s) {
    testing::expect_ok(sim.step());
    const ParticleStore& p = sim.particles();
    std::set<std::uint64_t> listed;
    for (const Pair& pr : sim.state().neighbors.pairs) listed.insert(pair_key(pr));
    std::uint64_t touching = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.size(); ++j) {
        const double sum = p.radius[i] + p.radius[j];
        if (!(min_image(p.position[i], p.position[j], sim.box()).squaredNorm() < sum * sum))
          continue;
        ++touching;
        c.ever.insert(testing::id_key(p, Pair{i, j, {0, 0, 0}, 0}).first);
        EXPECT_TRUE(listed.count(pair_key(Pair{i, j, {0, 0, 0}, 0})))
            << "step " << s << ": touching pair " << i << "," << j << " is not listed";
      }
    EXPECT_EQ(touching, sim.last_step().contacts) << "step " << s;
    if (::testing::Test::HasFailure()) break;
    c.touching += touching;
  }
  c.builds = sim.rebuilds() - b0;
  return c;
}

// The rebuild test alone: every particle listed with skin/2 (no speed margins).
SimulationOptions with_test(RebuildTest t) {
  SimulationOptions o;
  o.rebuild_test = t;
  o.margins.quantile = 0.0;
  return o;
}

// A resting 5 x 5 x 3 cubic bed of spheres R = 1 cm with 1.5 mm gaps (neighbours listed, not
// touching; ids 0..74) and a shooter (the last id) at 4 m/s along +x, aimed between two columns
// of the bed's middle layer.
constexpr double kBedRadius = 0.01;
InitialState shot_into_bed() {
  std::vector<Ball> balls;
  const double r = kBedRadius, pitch = 0.0215;
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b)
      for (int c = 0; c < 3; ++c)
        balls.push_back(Ball{{0.9 + a * pitch, 0.9 + b * pitch, 1.0 + c * pitch}, r});
  balls.push_back(Ball{{0.85, 0.9 + 2.5 * pitch, 1.0 + pitch}, r, {4.0, 0.0, 0.0}});
  return testing::scene(balls);
}

// Two spheres just outside the list's reach (gap = skin + 1e-9 at the first build): none
// listed, so the list must be rebuilt before they touch. One at rest and one flying at it,
// then both flying at each other (the bound's tight case: d_i = d_j = skin / 2 at contact).
TEST(RebuildTest, HeadOnApproachFromJustOutsideTheSkin) {
  DemParams prm = testing::test_params();
  prm.skin = 0.002;
  const double r = 0.01, gap = prm.skin + 1e-9;
  for (RebuildTest t : {RebuildTest::kTwoLargest, RebuildTest::kHalfSkin})
    for (double v_left : {0.0, -1.0}) {
      SCOPED_TRACE(::testing::Message() << "test " << static_cast<int>(t) << ", v_left " << v_left);
      const double x0 = 1.0, x1 = x0 + 2 * r + gap;
      Simulation sim(prm,
                     testing::scene({Ball{{x0, 1.0, 1.0}, r, {-v_left, 0.0, 0.0}},
                                     Ball{{x1, 1.0, 1.0}, r, {-1.0, 0.0, 0.0}}}),
                     with_test(t));
      ASSERT_TRUE(sim.state().neighbors.pairs.empty()) << "the pair starts outside the reach";
      const Checked c = run_checked(sim, 400);  // closing at 1 or 2 m/s: 2e-5 m a step at most
      EXPECT_GT(c.touching, 0u) << "the spheres should have collided";
      EXPECT_GE(c.builds, 1u);
    }
}

// A fast sphere shot into a resting cubic bed (no gravity): the bed is at rest until it is hit,
// so the exact bound waits for the fast sphere to cross the whole skin (about half the builds
// of the half-skin test); every touching pair is listed at every step under both tests.
TEST(RebuildTest, FastSphereIntoRestingBedBuildsLessAndMissesNothing) {
  DemParams prm = testing::test_params();
  prm.skin = 0.002;
  prm.mu_pp = 0.3;
  const InitialState init = shot_into_bed();
  Simulation exact(prm, init, with_test(RebuildTest::kTwoLargest));
  Simulation half(prm, init, with_test(RebuildTest::kHalfSkin));
  const int steps = 4000;  // 16 cm of flight: into the bed after about 750 steps
  const Checked e = run_checked(exact, steps);
  const Checked h = run_checked(half, steps);
  EXPECT_GT(e.ever.size(), 4u) << "the shooter should have set the bed in motion";
  EXPECT_GT(h.builds, 20u);
  EXPECT_LT(static_cast<double>(e.builds), 0.8 * static_cast<double>(h.builds))
      << "exact " << e.builds << " builds, half skin " << h.builds;
  std::printf("exact bound: %llu builds, half skin: %llu builds; %zu pairs touched\n",
              static_cast<unsigned long long>(e.builds), static_cast<unsigned long long>(h.builds),
              e.ever.size());
}

// Speed margins (SpeedMargins): the same shot with the shooter listed with a wide margin (the
// bed is at rest, v_ref = 0) builds far less often, and still misses no touching pair, before
// and after the bed is set in motion.
TEST(RebuildTest, SpeedMarginsBuildLessAndMissNothing) {
  DemParams prm = testing::test_params();
  prm.skin = 0.002;
  prm.mu_pp = 0.3;
  const double r = kBedRadius;
  const InitialState init = shot_into_bed();
  SimulationOptions with = with_test(RebuildTest::kTwoLargest);
  with.margins = SpeedMargins{};  // the defaults: quantile 0.9, up to 8 skin/2
  Simulation plain(prm, init, with_test(RebuildTest::kTwoLargest));
  Simulation margins(prm, init, with);
  const std::vector<double>& listed = margins.state().neighbors.ref_radius;
  const auto slot = testing::slots_by_id(margins.particles());  // the build renumbers
  EXPECT_EQ(listed[slot.back()], r + 7.0 * 0.5 * prm.skin) << "the shooter's margin: 7 skin/2";
  EXPECT_EQ(listed[slot.front()], r) << "a bed sphere at rest has none";
  const Checked p = run_checked(plain, 4000);
  const Checked m = run_checked(margins, 4000);
  EXPECT_GT(m.ever.size(), 4u) << "the shooter should have set the bed in motion";
  EXPECT_LT(static_cast<double>(m.builds), 0.5 * static_cast<double>(p.builds))
      << "margins " << m.builds << " builds, none " << p.builds;
  std::printf("speed margins: %llu builds, none: %llu builds\n",
              static_cast<unsigned long long>(m.builds), static_cast<unsigned long long>(p.builds));
}

}  // namespace
}  // namespace mgcd::dem
