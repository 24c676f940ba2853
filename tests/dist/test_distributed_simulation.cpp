// The distributed run against the one-process run of the same input: the same state_hash
// (particles, pair list, springs, wall springs) over a growing stage and a settling window, at
// 1 to 4 ranks (the mpirun of this executable), on the auto grid and on z layers, at 1 and 2
// threads per rank; the same step figures; and resumes across rank counts (a state gathered
// from N ranks goes on in one process, and one process's state goes on over N ranks).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/dist/distributed_simulation.hpp"
#include "../common/dem_scenes.hpp"

namespace mgcd::dist {
namespace {

struct Case {
  dem::DemParams params;
  dem::SimulationState start;  // primed, step 0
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

std::vector<GridDims> grids(const Comm& c) {
  return {GridDims{0, 0, 0}, GridDims{1, 1, c.size()}};
}

std::string name(GridDims d, int threads) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]) +
         ", " + std::to_string(threads) + " thread(s)";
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
      EXPECT_EQ(dem::state_hash(whole), dem::state_hash(ref.end)) << name(run.grid().dims(), threads);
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
      const CommStats& cs = run.comm_stats();
      EXPECT_EQ(cs.steps, kEnd);
      if (c.size() > 1) {
        EXPECT_GT(c.sum(cs.ghost_bytes), 0u);
      }
    }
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
