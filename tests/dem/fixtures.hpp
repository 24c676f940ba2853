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

/// Slot of each id (ids 0 .. n-1, as a scene without ids gets them): slots move when the
/// engine renumbers particles along its space-filling curve, ids do not.
inline std::vector<std::size_t> slots_by_id(const ParticleStore& p) {
  std::vector<std::size_t> slot(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) slot[p.id[k]] = k;
  return slot;
}

/// A listed pair named by its particles' ids (smaller first), and the sign that turns its
/// history into the history seen from the smaller id.
inline std::pair<std::uint64_t, double> id_key(const ParticleStore& p, const Pair& pr) {
  const std::uint64_t a = p.id[pr.i], b = p.id[pr.j];
  return a < b ? std::pair{(a << 32) | b, 1.0} : std::pair{(b << 32) | a, -1.0};
}

}  // namespace mgcd::dem::testing
