// Closed-form single-contact physics: head-on restitution (both damping laws, sphere-sphere and
// sphere-wall), a sphere resting on the wall, a sphere sliding into rolling.

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

namespace mgcd::dem {
namespace {

using testing::Ball;
using testing::scene;

// Two spheres approach head-on along x (no wall, no gravity); returns the restitution
// -(v1 - v2)_after / (v1 - v2)_before once the contact has opened again.
double pair_restitution(DemParams p, double r1, double r2, double v0) {
  const double m1 = sphere_mass(p.density, r1), m2 = sphere_mass(p.density, r2);
  p.dt = testing::pair_tc(m1, m2, p.k_n) / 200.0;
  const double gap = 1e-4;
  Simulation sim(p, scene({{Vec3d(1.0 - r1 - gap, 1.0, 1.0), r1, Vec3d(v0, 0, 0)},
                           {Vec3d(1.0 + r2 + gap, 1.0, 1.0), r2, Vec3d(-v0, 0, 0)}}));
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    testing::expect_ok(sim.step());
    if (sim.last_step().contacts > 0) touched = true;
    if (touched && sim.last_step().contacts == 0) break;
  }
  EXPECT_TRUE(touched);
  const auto& v = sim.particles().velocity;
  const auto slot = testing::slots_by_id(sim.particles());
  return -(v[slot[0]].x() - v[slot[1]].x()) / (2.0 * v0);
}

// A sphere moves onto the wall (no gravity); returns -v_z after / v_z before.
double wall_restitution(DemParams p, double r, double v0) {
  p.dt = contact_time(sphere_mass(p.density, r), p.k_n) / 200.0;
  Simulation sim(p, scene({{Vec3d(1.0, 1.0, r + 1e-4), r, Vec3d(0, 0, -v0)}}));
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    testing::expect_ok(sim.step());
    if (sim.last_step().wall_contacts > 0) touched = true;
    if (touched && sim.last_step().wall_contacts == 0) break;
  }
  EXPECT_TRUE(touched);
  return sim.particles().velocity[0].z() / v0;
}

TEST(Collision, HeadOnHystereticRestitution) {
  DemParams p = testing::test_params();
  p.damping = DampingModel::kHysteretic;
  p.gamma_n = 0.7;
  const double e = hysteretic_restitution(0.7);  // 0.420
  EXPECT_NEAR(pair_restitution(p, 0.05, 0.05, 0.5), e, 0.01 * e);
  EXPECT_NEAR(pair_restitution(p, 0.05, 0.02, 1.0), e, 0.01 * e);  // mass independent
  EXPECT_NEAR(wall_restitution(p, 0.05, 0.5), e, 0.01 * e);
  p.gamma_n = 0.3;
  const double e3 = hysteretic_restitution(0.3);
  EXPECT_NEAR(pair_restitution(p, 0.05, 0.05, 0.5), e3, 0.01 * e3);
  EXPECT_NEAR(wall_restitution(p, 0.005, 0.5), e3, 0.01 * e3);
}

TEST(Collision, HeadOnDashpotRestitution) {
  DemParams p = testing::test_params();
  p.damping = DampingModel::kLinearDashpot;
  for (double e : {0.3, 0.8}) {
    p.restitution = e;
    EXPECT_NEAR(pair_restitution(p, 0.05, 0.05, 0.5), e, 0.01 * e) << "e = " << e;
    EXPECT_NEAR(pair_restitution(p, 0.05, 0.005, 0.5), e, 0.01 * e) << "e = " << e;
    EXPECT_NEAR(wall_restitution(p, 0.05, 0.5), e, 0.01 * e) << "e = " << e;
  }
}

TEST(Collision, ElasticWithoutDamping) {
  DemParams p = testing::test_params();
  p.gamma_n = 0.0;
  EXPECT_NEAR(pair_restitution(p, 0.05, 0.03, 0.5), 1.0, 1e-3);
  EXPECT_NEAR(wall_restitution(p, 0.05, 0.5), 1.0, 1e-3);
}

// The dashpot has one rest state: overlap m g / k_n. Dropped from touching, the sphere settles
// there.
TEST(Resting, DashpotSettlesAtWeightOverStiffness) {
  DemParams p = testing::test_params();
  p.damping = DampingModel::kLinearDashpot;
  p.restitution = 0.3;
  p.gravity = 9.8;
  const double r = 0.05, m = sphere_mass(p.density, r);
  p.dt = contact_time(m, p.k_n) / 50.0;
  Simulation sim(p, scene({{Vec3d(1.0, 1.0, r + 0.002), r}}));
  testing::expect_ok(sim.run(static_cast<std::uint64_t>(0.2 / p.dt)));
  const double overlap = r - sim.particles().position[0].z();
  const double expected = m * p.gravity / p.k_n;
  EXPECT_NEAR(overlap, expected, 0.005 * expected);
  EXPECT_LT(std::fabs(sim.particles().velocity[0].z()), 1e-6);
}

// The hysteretic law has no single rest state: in the continuum a sphere sticks anywhere in
// the band m g / ((1 + gamma_n) k_n) .. m g / ((1 - gamma_n) k_n). Released at rest from first
// touch it stops at the turning point of its first compression, 2 m g / ((1 + gamma_n) k_n). In
// discrete time a contact at rest chatters (sgn(v_n) flips every step, the normal force
// alternates between (1 +- gamma_n) k_n xi_n), whose mean is k_n xi_n: a sphere put at
// m g / k_n stays there.
TEST(Resting, HystereticRestStates) {
  DemParams p = testing::test_params();
  p.gravity = 9.8;
  const double r = 0.05, m = sphere_mass(p.density, r);
  const double tc = contact_time(m, p.k_n), eq = m * p.gravity / p.k_n;
  {
    p.dt = tc / 200.0;
    Simulation sim(p, scene({{Vec3d(1.0, 1.0, r - eq), r}}));
    testing::expect_ok(sim.run(10000));
    double mean = 0.0, force = 0.0;
    for (int s = 0; s < 1000; ++s) {
      testing::expect_ok(sim.step());
      const double xi = r - sim.particles().position[0].z();
      EXPECT_NEAR(xi, eq, 0.01 * eq);
      mean += xi / 1000.0;
      force += sim.contacts().at(0).normal_force / 1000.0;
    }
    EXPECT_NEAR(mean, eq, 0.005 * eq);
    EXPECT_NEAR(force, m * p.gravity, 0.005 * m * p.gravity);
    // It chatters: the last force is one of (1 +- gamma_n) k_n xi_n.
    const double last = sim.contacts().at(0).normal_force;
    EXPECT_NEAR(std::fabs(last - m * p.gravity), p.gamma_n * m * p.gravity, 0.01 * m * p.gravity);
  }
  {
    p.dt = tc / 1000.0;
    Simulation sim(p, scene({{Vec3d(1.0, 1.0, r), r}}));
    testing::expect_ok(sim.run(3000));
    const double stuck = 2.0 * eq / (1.0 + p.gamma_n);
    EXPECT_NEAR(r - sim.particles().position[0].z(), stuck, 0.02 * stuck);
    EXPECT_GT(r - sim.particles().position[0].z(), 1.1 * eq);  // clearly not m g / k_n
  }
}

// Launched sliding without spin on a frictional wall: Coulomb friction mu m g decelerates the
// centre at mu g and spins the sphere up until v = R w, at t = 2 v0 / (7 mu g); from then on it
// rolls at 5/7 v0. The normal law is the dashpot, whose resting force is steady; under the
// hysteretic law's chatter (see HystereticRestStates) the cap alternates between
// (1 +- gamma_n) mu m g, and the spring cannot follow once the slip is slow.
TEST(Friction, SlidingSphereStartsRollingAtFiveSevenths) {
  DemParams p = testing::test_params();
  p.damping = DampingModel::kLinearDashpot;
  p.gravity = 9.8;
  p.mu_wall = 0.5;
  const double r = 0.05, m = sphere_mass(p.density, r), v0 = 1.0;
  const double eq = m * p.gravity / p.k_n;
  Simulation sim(p, scene({{Vec3d(0.5, 1.0, r - eq), r, Vec3d(v0, 0, 0)}}, {4.0, 2.0, 2.0}));
  const double t_roll = 2.0 * v0 / (7.0 * p.mu_wall * p.gravity);
  // Deceleration from two samples inside the sliding phase.
  const auto at = [&](double t) {
    testing::expect_ok(sim.run(static_cast<std::uint64_t>(std::llround(t / p.dt)) - sim.step_count()));
    return sim.particles().velocity[0].x();
  };
  const double t1 = 0.2 * t_roll, t2 = 0.8 * t_roll;
  const double v1 = at(t1), v2 = at(t2);
  const double decel = (v1 - v2) / (t2 - t1);
  EXPECT_NEAR(decel, p.mu_wall * p.gravity, 0.01 * p.mu_wall * p.gravity);
  // Rolling: average over several periods of the (undamped) tangential spring's oscillation.
  (void)at(1.5 * t_roll);
  double sum = 0.0, spin = 0.0;
  const int n = 2000;
  for (int s = 0; s < n; ++s) {
    testing::expect_ok(sim.step());
    sum += sim.particles().velocity[0].x();
    spin += sim.particles().omega[0].y() * r;
  }
  EXPECT_NEAR(sum / n, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  EXPECT_NEAR(spin / n, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);  // rolls without slip
}

}  // namespace
}  // namespace mgcd::dem
