// The distributed run against the one-process run of the same input: the same state_hash
// (particles, pair list, springs, wall springs) over a growing stage and a settling window, at
// 1 to 4 ranks (the mpirun of this executable), on the auto grid and on z layers, at 1 and 2
// threads per rank; the same step figures; resumes across rank counts (a state gathered from N
// ranks goes on in one process, and one process's state goes on over N ranks); and a fast
// sphere across every rank boundary and the seam, with a big sphere spanning several ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "../common/dem_scenes.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/dist/distributed_simulation.hpp"
#include "owned_tally.hpp"

namespace mgcd::dist {
namespace {

struct Case {
  dem::DemParams params;
  dem::SimulationState start;   // primed, step 0
  dem::SimulationState middle;  // one process at kMiddle
  dem::SimulationState end;     // one process at kEnd
  dem::StepStats last;
  std::uint64_t rebuilds = 0;
};

constexpr std::uint64_t kMiddle = 2000, kEnd = 3600;

// 150 spheres of 4 cm and 600 of 2 cm with random velocities and friction: grown over 3000
// steps (the radii change every step, gravity off), then settling under gravity (wall contacts);
// the list is rebuilt tens of times and renumbered every tenth build.
const Case& reference() {
  static const Case c = [] {
    Case r;
    r.params.mu_pp = 0.5;
    r.params.growing_steps = 3000;
    r.params.total_steps = 100000;
    dem::Simulation sim(r.params, testing::moving_binary_bed(150, 0.04, 600, 0.02, 3, 9));
    r.start = sim.state();
    if (!sim.run(kMiddle).ok()) throw std::runtime_error(sim.status().message);
    r.middle = sim.state();
    if (!sim.run(kEnd - kMiddle).ok()) throw std::runtime_error(sim.status().message);
    r.end = sim.state();
    r.last = sim.last_step();
    r.rebuilds = sim.rebuilds();
    return r;
  }();
  return c;
}

std::vector<GridDims> grids(const Comm& c) { return {GridDims{0, 0, 0}, GridDims{1, 1, c.size()}}; }

std::string name(GridDims d, int threads) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]) + ", " +
         std::to_string(threads) + " thread(s)";
}

TEST(DistributedSimulation, IsTheOneProcessRunBitForBit) {
  const Comm c = Comm::world();
  const Case& ref = reference();
  EXPECT_GT(ref.rebuilds, 20u);
  for (const int threads : {1, 2}) {
    par::ThreadLimit limit(threads);
    for (const GridDims d : grids(c)) {
      DistributedSimulation run(c, ref.params, ref.start, d);
      EXPECT_TRUE(run.run(kEnd).ok()) << run.local().status().message;
      const dem::SimulationState whole = run.gather();
      EXPECT_EQ(dem::state_hash(whole), dem::state_hash(ref.end))
          << name(run.grid().dims(), threads);
      EXPECT_EQ(dem::state_hash(whole.particles), dem::state_hash(ref.end.particles));
      EXPECT_EQ(run.local().rebuilds(), ref.rebuilds);
      const dem::StepStats& s = run.local().last_step();
      EXPECT_EQ(s.contacts, ref.last.contacts);
      EXPECT_EQ(s.wall_contacts, ref.last.wall_contacts);
      EXPECT_EQ(s.listed_pairs, ref.last.listed_pairs);
      EXPECT_EQ(s.max_overlap, ref.last.max_overlap);
      EXPECT_EQ(s.max_overlap_ratio, ref.last.max_overlap_ratio);
      EXPECT_EQ(s.max_speed, ref.last.max_speed);
      // The energies are per-particle exact sums here, per-leaf exact sums in one process.
      EXPECT_NEAR(s.kinetic_translational, ref.last.kinetic_translational,
                  1e-12 * ref.last.kinetic_translational);
      EXPECT_NEAR(s.kinetic_rotational, ref.last.kinetic_rotational,
                  1e-12 * ref.last.kinetic_rotational);
      // The ranks' figures come from their finishes' closing kicks; their twin, one pass over
      // the gathered state as one rank owning everything, gives the same bits.
      const std::vector<std::uint8_t> all(whole.particles.size(), 1);
      std::vector<std::uint64_t> slot(whole.particles.size());
      for (std::size_t k = 0; k < slot.size(); ++k) slot[k] = k;
      const dem::RankTally twin = dem::detail::owned_particle_tally(
          whole.particles, all, slot, ref.params.max_speed * ref.params.max_speed);
      EXPECT_EQ(s.kinetic_translational, twin.translational_energy());
      EXPECT_EQ(s.kinetic_rotational, twin.rotational_energy());
      EXPECT_EQ(s.wall_contacts, twin.wall_contacts);
      EXPECT_EQ(s.max_speed, std::sqrt(twin.max_speed2));
      const CommStats& cs = run.comm_stats();
      EXPECT_EQ(cs.steps, kEnd);
      if (c.size() > 1) {
        EXPECT_GT(c.sum(cs.ghost_bytes), 0u);
      }
    }
  }
}

// The load balancer moving the cuts at builds (rank 0's particles made to cost three times the
// others', in place of the clock): the same state as one process bit for bit, with rank 0's
// brick narrowed.
TEST(DistributedSimulation, ABalancedRunIsTheOneProcessRunBitForBit) {
  const Comm c = Comm::world();
  if (c.size() < 2) GTEST_SKIP() << "one rank has nothing to balance";
  const Case& ref = reference();
  for (const GridDims d : grids(c)) {
    DistributedSimulation run(c, ref.params, ref.start, d);
    BalanceOptions b;
    b.test_seconds_per_particle.assign(static_cast<std::size_t>(c.size()), 1.0);
    b.test_seconds_per_particle[0] = 3.0;
    run.set_balance(b);
    EXPECT_TRUE(run.run(kEnd).ok()) << run.local().status().message;
    EXPECT_EQ(dem::state_hash(run.gather()), dem::state_hash(ref.end))
        << name(run.grid().dims(), 1);
    EXPECT_GT(run.comm_stats().balances, 0u);
    // Rank 0's brick: narrower than the even one along an axis that is cut.
    const BrickGrid even(ref.end.box, run.grid().dims());
    bool narrower = false;
    for (int a = 0; a < 3; ++a)
      if (run.grid().dims()[static_cast<std::size_t>(a)] > 1)
        narrower = narrower || run.grid().cuts(a)[1] < even.cuts(a)[1];
    EXPECT_TRUE(narrower) << name(run.grid().dims(), 1);
  }
}

TEST(DistributedSimulation, ResumesAcrossRankCounts) {
  const Comm c = Comm::world();
  const Case& ref = reference();
  // N ranks up to the middle, then one process (a checkpoint written by N ranks, resumed alone).
  DistributedSimulation first(c, ref.params, ref.start, {0, 0, 0});
  (void)first.run(kMiddle);
  dem::SimulationState middle = first.gather();
  EXPECT_EQ(dem::state_hash(middle), dem::state_hash(ref.middle));
  dem::Simulation alone(ref.params, std::move(middle));
  (void)alone.run(kEnd - kMiddle);
  EXPECT_EQ(dem::state_hash(alone.state()), dem::state_hash(ref.end));
  // One process up to the middle, then N ranks.
  DistributedSimulation second(c, ref.params, ref.middle, {0, 0, 0});
  (void)second.run(kEnd - kMiddle);
  EXPECT_EQ(dem::state_hash(second.gather()), dem::state_hash(ref.end));
}

}  // namespace
}  // namespace mgcd::dist

namespace mgcd::dist {
namespace {

// A layer of 625 small spheres on the floor in contact, a big sphere (R = 0.2 in a box of side 1:
// wider than a 4-rank column) drifting through them, and a fast small sphere flying over the
// bed at 40 m/s across every column boundary and the periodic seam (1.2 box sides in 3,000
// steps): the distributed run ends with the one-process state bit for bit, the fast sphere
// crossed the whole box, and the big sphere is held (owned or ghost) by several ranks.
TEST(DistributedSimulation, FastAndBigSpheresCrossRanksAndTheSeam) {
  const Comm c = Comm::world();
  dem::InitialState s;
  s.box = {1.0, 1.0, 1.0};
  auto add = [&](dem::Vec3d x, double r, dem::Vec3d v) {
    s.position.push_back(x);
    s.radius.push_back(r);
    s.velocity.push_back(v);
  };
  // A layer on the floor, neighbours overlapping by 0.1 mm and the floor by 0.5 mm (the floor
  // throws them up, and they collide).
  for (int a = 0; a < 25; ++a)
    for (int b = 0; b < 25; ++b)
      add({0.02 + 0.0399 * a, 0.02 + 0.0399 * b, 0.0195}, 0.02,
          {0.3 * ((a % 3) - 1), 0.3 * ((b % 3) - 1), 0.0});
  add({0.5, 0.5, 0.45}, 0.2, {3.0, 1.0, -1.0});
  add({0.1, 0.9, 0.85}, 0.02, {40.0, 13.0, 0.0});
  dem::DemParams params;
  params.growing_steps = 0;
  params.total_steps = 100000;
  params.mu_pp = 0.5;
  dem::Simulation one(params, s);
  const dem::SimulationState start = one.state();
  std::uint64_t contacts = 0;  // the most seen at once
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(one.run(100).ok()) << one.status().message;
    contacts = std::max(contacts, one.last_step().contacts);
  }

  DistributedSimulation run(c, params, start, {0, 0, 0});
  EXPECT_TRUE(run.run(3000).ok()) << run.local().status().message;
  const dem::SimulationState whole = run.gather();
  EXPECT_EQ(dem::state_hash(whole), dem::state_hash(one.state()));
  // The fast sphere (id 626) kept above 35 m/s in x for 0.03 s: more than a box side, through
  // every column and the seam.
  std::size_t fast = 0;
  while (fast < whole.particles.size() && whole.particles.id[fast] != 626) ++fast;
  ASSERT_LT(fast, whole.particles.size());
  EXPECT_GT(whole.particles.velocity[fast].x(), 35.0);
  EXPECT_GT(one.rebuilds(), 10u);
  // Ranks that hold the big sphere (id 625): its owner and, as a ghost, every rank that owns a
  // particle within its reach (ghost_rule.hpp); resting on the layer across a column boundary,
  // that is more than one.
  const dem::ParticleStore& lp = run.local().particles();
  const bool holds = std::find(lp.id.begin(), lp.id.end(), 625u) != lp.id.end();
  EXPECT_GE(c.sum(std::uint64_t{holds ? 1u : 0u}), std::uint64_t(std::min(c.size(), 2)));
  EXPECT_GT(contacts, 100u);
}

}  // namespace
}  // namespace mgcd::dist
