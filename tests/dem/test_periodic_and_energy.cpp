// Periodic images and energy conservation.

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "mgcd/core/workloads.hpp"
#include "mgcd/dem/measures.hpp"

namespace mgcd::dem {
namespace {

using testing::Ball;
using testing::scene;

double wrapped_diff(double a, double b, double l) {
  double d = a - b;
  return d - l * std::round(d / l);
}

// A frictional, spinning, oblique pair placed across the x and y boundaries behaves as the same
// pair in the middle of the box.
TEST(Periodic, PairAcrossBoundaryMatchesInterior) {
  DemParams p = testing::test_params();
  p.mu_pp = 0.5;
  p.dt = 2e-5;
  const PackingBox box{1.0, 1.2, 2.0};
  const double r1 = 0.05, r2 = 0.04;
  const Vec3d rel(0.085, 0.02, 0.01);  // centre 2 minus centre 1: overlapping by ~3 mm
  const Vec3d v1(0.3, -0.2, 0.1), v2(-0.4, 0.5, 0.0), w1(3.0, -1.0, 2.0), w2(-2.0, 4.0, 1.0);
  auto make = [&](Vec3d c1) {
    return Simulation(p, scene({{c1, r1, v1, w1}, {c1 + rel, r2, v2, w2}}, box));
  };
  Simulation inside = make(Vec3d(0.5, 0.6, 1.0));
  Simulation across = make(Vec3d(box.lx - 0.04, box.ly - 0.01, 1.0));  // partner wraps to x, y ~ 0
  ASSERT_EQ(across.state().neighbors.pairs.size(), 1u);
  EXPECT_NE(across.state().neighbors.pairs[0].shift[0], 0);
  int touching = 0;
  for (int s = 0; s < 400; ++s) {
    testing::expect_ok(inside.step());
    testing::expect_ok(across.step());
    touching += static_cast<int>(inside.last_step().contacts);
    ASSERT_EQ(inside.last_step().contacts, across.last_step().contacts) << "step " << s;
  }
  EXPECT_GT(touching, 10);
  const ParticleStore &a = inside.particles(), &b = across.particles();
  const auto sa = testing::slots_by_id(a), sb = testing::slots_by_id(b);
  for (int id = 0; id < 2; ++id) {
    const std::size_t ka = sa[id], kb = sb[id];
    for (int ax = 0; ax < 3; ++ax) {
      EXPECT_NEAR(a.velocity[ka][ax], b.velocity[kb][ax], 1e-10);
      EXPECT_NEAR(a.omega[ka][ax], b.omega[kb][ax], 1e-8);
      EXPECT_NEAR(a.force[ka][ax], b.force[kb][ax], 1e-6);
    }
    // Same relative motion: compare displacements from the start, modulo the periods.
    EXPECT_NEAR(wrapped_diff(a.position[ka].x() - 0.5, b.position[kb].x() - (box.lx - 0.04), box.lx),
                0.0, 1e-12);
    EXPECT_NEAR(wrapped_diff(a.position[ka].y() - 0.6, b.position[kb].y() - (box.ly - 0.01), box.ly),
                0.0, 1e-12);
  }
  // The interaction did something: velocities changed.
  EXPECT_GT((a.velocity[sa[0]] - v1).norm(), 0.05);
}

// gamma_n = 0, mu = 0: a gas of elastic spheres bouncing on the elastic wall under gravity in a
// periodic box conserves kinetic + gravitational + spring energy.
TEST(Energy, ElasticGasConservesEnergy) {
  DemParams p = testing::test_params();
  p.gamma_n = 0.0;
  p.gravity = 9.8;
  const double r = 0.02;
  // Verlet's energy error comes from the contacts' onsets and ends, ~ (dt / t_c)^1.5 here:
  // t_c / 40 gives ~1e-4, t_c / 80 ~3e-5 (measured), and no drift after the first collisions.
  p.dt = contact_time(0.5 * sphere_mass(p.density, r), p.k_n) / 80.0;
  const PackingBox box{0.4, 0.4, 0.8};
  InitialState s;
  s.box = box;
  workloads::Rng rng(7);
  // 10 x 10 x 3 lattice, random velocities up to 1 m/s.
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 3; ++k) {
        s.position.emplace_back(0.04 * i + 0.02, 0.04 * j + 0.02, 0.05 + 0.06 * k);
        s.radius.push_back(r);
        s.velocity.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      }
  Simulation sim(p, s);
  auto total = [&] {
    const Energies e = energies(sim.particles(), p.gravity);
    // The spring energy of the last force evaluation, at the current positions.
    return e.kinetic() + e.potential + sim.elastic_energy();
  };
  testing::expect_ok(sim.step());
  const double e0 = total();
  std::uint64_t collisions = 0;
  double worst = 0.0;
  for (int s2 = 0; s2 < 100000; ++s2) {
    testing::expect_ok(sim.step());
    collisions += sim.last_step().contacts;
    if (s2 % 1000 == 0) worst = std::max(worst, std::fabs(total() - e0) / e0);
  }
  const double drift = std::fabs(total() - e0) / e0;
  EXPECT_LT(drift, 1e-4);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(collisions, 100000u);  // contact-steps: it really is a colliding gas
  RecordProperty("relative_drift", std::to_string(drift));
}

}  // namespace
}  // namespace mgcd::dem
