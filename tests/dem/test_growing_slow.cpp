// Slow physics check (ctest label "slow"): the paper's growing protocol with 10^4 monosize
// spheres stays stable.

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "mgcd/dem/measures.hpp"

namespace mgcd::dem {
namespace {

TEST(GrowingSlow, TenThousandSpheresInThePaperBoxStayStable) {
  DemParams p;  // the paper: dt = 1e-5, 2e4 growing steps, k_n = k_s = 1e7, gamma_n = 0.7
  p.mu_pp = 0.0;
  p.total_steps = 30000;
  const std::size_t n = 10000;
  const double r = 0.05;
  Simulation sim(p, make_growing_state(std::vector<double>(n, r), 2024));
  EXPECT_TRUE(sim.warnings().empty());
  // Growth compresses the gas at 2 dR/dt = 0.5 m/s between neighbours; the collisions heat it
  // (a Fermi-like pump: each bounce off a growing neighbour gains ~(1 + e) dR/dt) to ~2 m/s rms
  // when the radii reach their targets (fastest seen: 6.3 m/s); then gravity takes over. A
  // blow-up (dt instability, a lost contact) grows without bound: 10 m/s is far from both.
  const double bound = 10.0;
  double fastest = 0.0, worst_overlap = 0.0;
  while (!sim.status().finished()) {
    testing::expect_ok(sim.run(500));
    fastest = std::max(fastest, sim.last_step().max_speed);
    worst_overlap = std::max(worst_overlap, sim.last_step().max_overlap_ratio);
    ASSERT_LT(sim.last_step().max_speed, bound) << "step " << sim.step_count();
  }
  EXPECT_EQ(sim.status().end, RunEnd::kStepLimit);
  for (double x : sim.particles().radius) ASSERT_EQ(x, r);
  // Impacts at the hot end of growth reach ~5 % of R (v / sqrt(k_n / m_eff) at ~10 m/s).
  EXPECT_LT(worst_overlap, 0.1);
  // After the growth the box is half full: packing fraction of the whole box ~ 0.5.
  const PackingDensity d = packing_density(sim.particles(), sim.box(), 0.0);
  EXPECT_GT(d.density, 0.3);
  RecordProperty("max_speed", std::to_string(fastest));
  RecordProperty("max_overlap_ratio", std::to_string(worst_overlap));
  RecordProperty("rebuilds", std::to_string(sim.rebuilds()));
}

}  // namespace
}  // namespace mgcd::dem
