#pragma once
// Small scenes shared by the dem tests: a few spheres in a big periodic box, with chosen
// positions and velocities, and helpers to read the result.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mgcd/dem/params.hpp"
#include "mgcd/dem/simulation.hpp"

namespace mgcd::dem::testing {

/// Params of a closed-form test: the paper's material, no growing stage, no gravity.
inline DemParams test_params() {
  DemParams p;
  p.growing_steps = 0;
  p.total_steps = 100000000;
  p.gravity = 0.0;
  p.mu_pp = 0.0;
  p.mu_wall = 0.0;
  return p;
}

struct Ball {
  Vec3d x;
  double r;
  Vec3d v = Vec3d::Zero();
  Vec3d w = Vec3d::Zero();
};

inline InitialState scene(const std::vector<Ball>& balls, PackingBox box = {2.0, 2.0, 2.0}) {
  InitialState s;
  s.box = box;
  for (const Ball& b : balls) {
    s.position.push_back(b.x);
    s.radius.push_back(b.r);
    s.velocity.push_back(b.v);
    s.omega.push_back(b.w);
  }
  return s;
}

/// t_c of a pair of the given masses under k_n.
inline double pair_tc(double m1, double m2, double kn) {
  return contact_time(m1 * m2 / (m1 + m2), kn);
}

inline void expect_ok(const RunStatus& s) { ASSERT_TRUE(s.ok()) << s.message; }

}  // namespace mgcd::dem::testing
