// Parameter validation, the stability guard, the growing protocol, run-ending criteria.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fixtures.hpp"
#include "mgcd/dem/measures.hpp"
#include "mgcd/dem/stability.hpp"

namespace mgcd::dem {
namespace {

using testing::Ball;
using testing::scene;

TEST(Params, DefaultsAreValid) { EXPECT_EQ(validate(DemParams{}), ""); }

TEST(Params, EveryBadFieldIsNamed) {
  struct Case {
    const char* field;
    void (*set)(DemParams&);
  };
  const Case cases[] = {
      {"k_n", [](DemParams& p) { p.k_n = 0.0; }},
      {"k_s", [](DemParams& p) { p.k_s = -1.0; }},
      {"gamma_n", [](DemParams& p) { p.gamma_n = 1.0; }},
      {"restitution", [](DemParams& p) { p.damping = DampingModel::kLinearDashpot; p.restitution = 0.0; }},
      {"mu_pp", [](DemParams& p) { p.mu_pp = -0.1; }},
      {"mu_wall", [](DemParams& p) { p.mu_wall = std::nan(""); }},
      {"density", [](DemParams& p) { p.density = 0.0; }},
      {"gravity", [](DemParams& p) { p.gravity = -9.8; }},
      {"dt", [](DemParams& p) { p.dt = 0.0; }},
      {"skin", [](DemParams& p) { p.skin = 0.0; }},
      {"total_steps", [](DemParams& p) { p.total_steps = p.growing_steps - 1; }},
      {"settled_ke_per_particle", [](DemParams& p) { p.settled_ke_per_particle = -1.0; }},
      {"max_speed", [](DemParams& p) { p.max_speed = 0.0; }},
      {"max_overlap_ratio", [](DemParams& p) { p.max_overlap_ratio = -1.0; }},
  };
  for (const Case& c : cases) {
    DemParams p;
    c.set(p);
    const std::string e = validate(p);
    EXPECT_NE(e.find(std::string("DemParams.") + c.field + " "), std::string::npos) << e;
    EXPECT_THROW(Simulation(p, scene({{Vec3d(1, 1, 1), 0.05}})), std::invalid_argument);
  }
}

TEST(Params, BadInitialStateIsNamed) {
  DemParams p = testing::test_params();
  InitialState s = scene({{Vec3d(1, 1, 1), 0.05}, {Vec3d(1.5, 1, 1), -0.05}});
  EXPECT_NE(validate(s, p.skin).find("radius[1]"), std::string::npos);
  s = scene({{Vec3d(1, 1, 1), 0.05}, {Vec3d(1.5, 1, std::nan("")), 0.05}});
  EXPECT_NE(validate(s, p.skin).find("particle 1"), std::string::npos);
  s = scene({{Vec3d(0.1, 0.1, 1), 0.05}}, PackingBox{0.2, 1.0, 1.0});
  EXPECT_NE(validate(s, p.skin).find("4 (R_max + skin/2)"), std::string::npos);
  EXPECT_THROW(Simulation(p, s), std::invalid_argument);
}

TEST(Guard, TimeStepWarning) {
  DemParams p = testing::test_params();
  const double r = 0.005, tc = testing::pair_tc(sphere_mass(p.density, r), sphere_mass(p.density, r), p.k_n);
  p.dt = tc / 5.0;
  Simulation coarse(p, scene({{Vec3d(1, 1, 1), r}, {Vec3d(1.5, 1, 1), 0.05}, {Vec3d(1, 1.5, 1), r}}));
  ASSERT_EQ(coarse.warnings().size(), 1u);
  EXPECT_NE(coarse.warnings()[0].find("t_c/10"), std::string::npos) << coarse.warnings()[0];
  EXPECT_NEAR(smallest_contact_time(coarse.particles(), p.k_n), tc, 1e-15);
  p.dt = tc / 20.0;
  Simulation fine(p, scene({{Vec3d(1, 1, 1), r}, {Vec3d(1.5, 1, 1), 0.05}, {Vec3d(1, 1.5, 1), r}}));
  EXPECT_TRUE(fine.warnings().empty());
  // The paper's dt = 1e-5 s and two 5 mm steel spheres: ~4.5 steps per contact, warned.
  DemParams paper;
  paper.growing_steps = 0;
  Simulation binary(paper, scene({{Vec3d(1, 1, 1), 0.005}, {Vec3d(1.5, 1, 1), 0.005}}));
  EXPECT_EQ(binary.warnings().size(), 1u);
}

TEST(Guard, BlowUpStopsWithAMessage) {
  DemParams p = testing::test_params();
  const double r = 0.05;
  p.dt = 2.0 * testing::pair_tc(sphere_mass(p.density, r), sphere_mass(p.density, r), p.k_n);
  Simulation sim(p, scene({{Vec3d(1.0 - r, 1, 1), r, Vec3d(20, 0, 0)},
                           {Vec3d(1.0 + r, 1, 1), r, Vec3d(-20, 0, 0)}}));
  const RunStatus s = sim.run(1000);
  ASSERT_EQ(s.end, RunEnd::kError);
  EXPECT_NE(s.message.find("runaway"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("particle slot"), std::string::npos) << s.message;
  const std::uint64_t at = sim.step_count();
  EXPECT_LT(at, 1000u);
  const RunStatus again = sim.step();  // sticky: never goes on
  EXPECT_EQ(again.end, RunEnd::kError);
  EXPECT_EQ(sim.step_count(), at);
  for (const Vec3d& x : sim.particles().position) EXPECT_TRUE(std::isfinite(x.norm()));
}

TEST(Guard, SpeedLimit) {
  DemParams p = testing::test_params();
  p.max_speed = 0.5;
  Simulation sim(p, scene({{Vec3d(1, 1, 1), 0.05, Vec3d(1.0, 0, 0)}}));
  const RunStatus s = sim.step();
  ASSERT_EQ(s.end, RunEnd::kError);
  EXPECT_NE(s.message.find("speed runaway at step 0"), std::string::npos) << s.message;
}

TEST(Protocol, GrowingRampsRadiiWithoutGravityThenSettles) {
  DemParams p = testing::test_params();
  p.gravity = 9.8;
  p.growing_steps = 100;
  p.total_steps = 300;
  Simulation sim(p, scene({{Vec3d(1, 1, 1), 0.05}, {Vec3d(1.5, 1.5, 1), 0.02}}));
  EXPECT_EQ(sim.particles().radius[0], 0.0);
  EXPECT_NEAR(sim.particles().mass[0], sphere_mass(p.density, 0.05), 1e-15);  // target mass
  testing::expect_ok(sim.run(40));
  auto slot = testing::slots_by_id(sim.particles());
  EXPECT_EQ(sim.stage(), Stage::kGrowing);
  EXPECT_NEAR(sim.particles().radius[slot[0]], 0.05 * 40 / 100, 1e-15);
  EXPECT_NEAR(sim.particles().radius[slot[1]], 0.02 * 40 / 100, 1e-15);
  EXPECT_EQ(sim.particles().velocity[slot[0]].z(), 0.0);  // no gravity while growing
  testing::expect_ok(sim.run(60));
  slot = testing::slots_by_id(sim.particles());
  EXPECT_EQ(sim.particles().radius[slot[0]], 0.05);
  EXPECT_EQ(sim.stage(), Stage::kSettling);
  EXPECT_EQ(sim.particles().velocity[slot[0]].z(), 0.0);
  const RunStatus end = sim.run_to_end();
  EXPECT_EQ(end.end, RunEnd::kStepLimit);
  EXPECT_EQ(sim.step_count(), 300u);
  // 200 steps of free fall; the first half kick still used the gravity-free force of step 99.
  slot = testing::slots_by_id(sim.particles());
  EXPECT_NEAR(sim.particles().velocity[slot[0]].z(), -9.8 * 199.5 * p.dt, 1e-12);
  EXPECT_EQ(sim.step().end, RunEnd::kStepLimit);
  EXPECT_EQ(sim.step_count(), 300u);
}

TEST(Protocol, SettledCriterionEndsTheRun) {
  DemParams p = testing::test_params();
  p.damping = DampingModel::kLinearDashpot;
  p.gravity = 9.8;
  p.total_steps = 1000000;
  p.settled_ke_per_particle = 1e-9;
  p.settle_min_steps = 100;
  Simulation sim(p, scene({{Vec3d(1, 1, 0.06), 0.05}}));
  const RunStatus s = sim.run_to_end();
  EXPECT_EQ(s.end, RunEnd::kSettled) << s.message;
  EXPECT_LT(sim.step_count(), 100000u);
  EXPECT_GT(sim.step_count(), 100u);
  EXPECT_LT(energies(sim.particles(), 0.0).kinetic(), 1e-9);
}

TEST(Output, ContactsAndCoordination) {
  DemParams p = testing::test_params();
  p.gravity = 9.8;
  const double r = 0.05;
  Simulation sim(p, scene({{Vec3d(1, 1, r - 2e-4), r}, {Vec3d(1, 1, 3 * r - 3e-4), r},
                           {Vec3d(1.5, 1, 1.0), 0.01}}));
  testing::expect_ok(sim.step());
  const std::vector<ContactRecord> c = sim.contacts();
  const ParticleStore& ps = sim.particles();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(std::min(ps.id[c[0].i], ps.id[c[0].j]), 0u);
  EXPECT_EQ(std::max(ps.id[c[0].i], ps.id[c[0].j]), 1u);
  EXPECT_EQ(c[1].j, ContactRecord::kWall);
  EXPECT_EQ(ps.id[c[1].i], 0u);
  // Hysteretic: the applied normal force is (1 + s gamma_n) k_n xi_n, s in {-1, 0, 1}.
  for (const ContactRecord& x : c) {
    const double ratio = x.normal_force / (p.k_n * x.overlap) - 1.0;
    EXPECT_NEAR(std::fabs(ratio) * (std::fabs(ratio) - p.gamma_n), 0.0, 1e-9) << ratio;
  }
  const std::vector<std::uint32_t> z = sim.coordination();
  const auto slot = testing::slots_by_id(ps);
  EXPECT_EQ(z[slot[0]], 2u);
  EXPECT_EQ(z[slot[1]], 1u);
  EXPECT_EQ(z[slot[2]], 0u);
  EXPECT_EQ(sim.detect_stats().n, 3u);
}

}  // namespace
}  // namespace mgcd::dem
