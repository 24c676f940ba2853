// Neighbour list (completeness, validity between builds, history across builds) and
// thread-count determinism, resume.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "../common/dem_scenes.hpp"
#include "fixtures.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/measures.hpp"

namespace mgcd::dem {
namespace {

// 400 spheres R = 2 cm and 100 of R = 4 cm grown in the paper's box over 8000 steps (dR/dt =
// 0.5 and 0.25 m/s), with random initial velocities, then settling with friction.
DemParams mixed_params() {
  DemParams p;
  p.mu_pp = 0.5;
  p.mu_wall = 0.5;
  p.growing_steps = 8000;
  p.total_steps = 100000;
  return p;
}

InitialState mixed_state() { return mgcd::testing::moving_binary_bed(100, 0.04, 400, 0.02, 11, 5); }

// Minimum-image branch vector on x, y.
Vec3d min_image(const Vec3d& a, const Vec3d& b, const PackingBox& box) {
  Vec3d d = a - b;
  d.x() -= box.lx * std::round(d.x() / box.lx);
  d.y() -= box.ly * std::round(d.y() / box.ly);
  return d;
}

// The margins a build should give (neighbor_list.hpp, SpeedMargins), written out from the
// particles' speeds: v_ref is the quantile of the sorted speeds.
std::vector<double> expected_margins(const ParticleStore& p, const PackingBox& box, double skin,
                                     const SpeedMargins& mg) {
  std::vector<double> speed(p.size()), m(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) speed[i] = p.velocity[i].norm();
  std::vector<double> sorted = speed;
  std::sort(sorted.begin(), sorted.end());
  const double v_ref =
      sorted[static_cast<std::size_t>(mg.quantile * static_cast<double>(p.size() - 1))];
  const double h = 0.5 * skin, cap = 0.24 * std::min(box.lx, box.ly) - h;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(speed[i] > v_ref)) continue;
    const double want = v_ref > 0.0 ? h * (speed[i] / v_ref - 1.0) : (mg.max_ratio - 1.0) * h;
    m[i] = std::max(0.0, std::min({want, (mg.max_ratio - 1.0) * h, cap - p.radius[i]}));
  }
  return m;
}

// After a build the list holds exactly the pairs whose listed spheres (radius R + m + skin/2,
// m the speed margin) overlap, each with its minimum-image shift; with the margins off, exactly
// the pairs within R_i + R_j + skin.
TEST(NeighborList, EqualsBruteForceAfterBuild) {
  for (const double quantile : {0.9, 0.0}) {
    SCOPED_TRACE(::testing::Message() << "margin quantile " << quantile);
    SimulationOptions options;
    options.margins.quantile = quantile;
    Simulation sim(mixed_params(), mixed_state(), options);
    testing::expect_ok(sim.run(7500));
    ASSERT_TRUE(sim.rebuild_neighbors().empty());
    const ParticleStore& p = sim.particles();
    const double skin = sim.params().skin;
    const std::vector<double>& listed = sim.state().neighbors.ref_radius;
    std::vector<double> m(p.size(), 0.0);
    if (quantile > 0.0) m = expected_margins(p, sim.box(), skin, options.margins);
    std::size_t with_margin = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(listed[i], p.radius[i] + m[i]) << "particle " << i;
      with_margin += m[i] > 0.0 ? 1 : 0;
    }
    if (quantile > 0.0) {
      EXPECT_GT(with_margin, p.size() / 20) << "the fastest tenth has margins";
    }
    std::vector<Pair> expect;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.size(); ++j) {
        const double reach = listed[i] + listed[j] + skin;
        if (min_image(p.position[i], p.position[j], sim.box()).squaredNorm() <= reach * reach)
          expect.push_back({i, j, {0, 0, 0}, 0});
      }
    const PairList& got = sim.state().neighbors.pairs;
    ASSERT_EQ(got.size(), expect.size());
    for (std::size_t q = 0; q < got.size(); ++q) {
      ASSERT_EQ(got[q].i, expect[q].i);
      ASSERT_EQ(got[q].j, expect[q].j);
      const Vec3d d = branch(p, sim.box(), got[q]);
      const Vec3d mi = min_image(p.position[got[q].i], p.position[got[q].j], sim.box());
      ASSERT_NEAR((d - mi).norm(), 0.0, 1e-12) << "pair " << q << " has a wrong image shift";
    }
  }
}

// A pair mask (a distributed rank's owned slots) lists exactly the unmasked list's pairs with
// a kept end, each with the history the unmasked build carried; a wrong-sized mask is refused.
TEST(NeighborList, PairMaskKeepsThePairsWithAKeptEnd) {
  Simulation sim(mixed_params(), mixed_state());
  testing::expect_ok(sim.run(7500));
  const SimulationState s0 = sim.state();
  std::mt19937_64 rng(3);
  for (int share : {0, 1, 3, 4}) {
    SCOPED_TRACE(::testing::Message() << "kept share " << share << "/4");
    std::vector<std::uint8_t> keep(s0.particles.size());
    for (auto& k : keep) k = static_cast<int>(rng() % 4) < share ? 1 : 0;
    ParticleStore pa = s0.particles, pb = s0.particles;
    NeighborState a = s0.neighbors, b = s0.neighbors;
    NeighborList all, masked;
    masked.set_pair_mask(keep);
    ASSERT_TRUE(all.rebuild(pa, s0.box, sim.params().skin, a).empty());
    ASSERT_TRUE(masked.rebuild(pb, s0.box, sim.params().skin, b).empty());
    std::vector<Pair> want;
    std::vector<Vec3d> want_history;
    for (std::size_t q = 0; q < a.pairs.size(); ++q)
      if (keep[a.pairs[q].i] || keep[a.pairs[q].j]) {
        want.push_back(a.pairs[q]);
        want_history.push_back(a.history[q]);
      }
    ASSERT_EQ(b.pairs.size(), want.size());
    for (std::size_t q = 0; q < want.size(); ++q) {
      ASSERT_EQ(pair_key(b.pairs[q]), pair_key(want[q])) << "pair " << q;
      ASSERT_EQ(b.pairs[q].shift, want[q].shift) << "pair " << q;
      ASSERT_EQ(b.history[q], want_history[q]) << "pair " << q;
    }
    if (share == 4) {
      EXPECT_EQ(b.pairs.size(), a.pairs.size());
    }
    if (share == 0) {
      EXPECT_TRUE(b.pairs.empty());
    }
    EXPECT_EQ(masked.incidence().i_start.back(), b.pairs.size());
  }
  std::vector<std::uint8_t> short_mask(s0.particles.size() - 1, 1);
  NeighborList bad;
  bad.set_pair_mask(short_mask);
  ParticleStore p = s0.particles;
  NeighborState n = s0.neighbors;
  const std::string e = bad.rebuild(p, s0.box, sim.params().skin, n);
  EXPECT_NE(e.find("pair mask"), std::string::npos) << e;
  EXPECT_EQ(n.builds, s0.neighbors.builds) << "a refused build leaves the list as it was";
  EXPECT_EQ(n.pairs.size(), s0.neighbors.pairs.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    ASSERT_EQ(p.position[k], s0.particles.position[k]) << "slot " << k << " was moved (wrapped)";
}

TEST(NeighborList, EveryTouchingPairIsListedBetweenBuilds) {
  DemParams prm = mixed_params();
  prm.skin = 0.002;  // tight: many builds
  Simulation sim(prm, mixed_state());
  const std::uint64_t builds0 = sim.rebuilds();
  std::uint64_t most = 0;
  for (int s = 0; s < 8800; ++s) {
    testing::expect_ok(sim.step());
    if (s % 40 != 0) continue;
    const ParticleStore& p = sim.particles();
    std::map<std::uint64_t, int> listed;
    for (const Pair& pr : sim.state().neighbors.pairs) listed[pair_key(pr)] = 1;
    std::uint64_t touching = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.size(); ++j) {
        const double sum = p.radius[i] + p.radius[j];
        if (min_image(p.position[i], p.position[j], sim.box()).squaredNorm() < sum * sum) {
          ++touching;
          ASSERT_TRUE(listed.count(pair_key(Pair{i, j, {0, 0, 0}, 0})))
              << "step " << s << ": touching pair " << i << "," << j << " not listed";
        }
      }
    ASSERT_EQ(touching, sim.last_step().contacts) << "step " << s;
    most = std::max(most, touching);
  }
  EXPECT_GT(sim.rebuilds() - builds0, 20u);
  EXPECT_GT(most, 100u);
}

TEST(NeighborList, HistorySurvivesRebuildUnchanged) {
  Simulation a(mixed_params(), mixed_state());
  Simulation b(mixed_params(), mixed_state());
  testing::expect_ok(a.run(8600));
  testing::expect_ok(b.run(8600));
  ASSERT_EQ(state_hash(a.state()), state_hash(b.state()));
  // Histories by the ids of the pair (the extra build may renumber the slots).
  std::map<std::uint64_t, Vec3d> before;
  const NeighborState& nb = a.state().neighbors;
  for (std::size_t q = 0; q < nb.pairs.size(); ++q) {
    if (nb.history[q].squaredNorm() == 0.0) continue;
    const auto [key, sign] = testing::id_key(a.particles(), nb.pairs[q]);
    before[key] = sign * nb.history[q];
  }
  ASSERT_GT(before.size(), 50u) << "the scene should have frictional contacts";
  const std::uint64_t builds = a.rebuilds();
  ASSERT_TRUE(a.rebuild_neighbors().empty());
  EXPECT_EQ(a.rebuilds(), builds + 1);
  std::size_t found = 0;
  for (std::size_t q = 0; q < nb.pairs.size(); ++q) {
    const auto [key, sign] = testing::id_key(a.particles(), nb.pairs[q]);
    auto it = before.find(key);
    if (it == before.end()) {
      EXPECT_EQ(nb.history[q].squaredNorm(), 0.0);
      continue;
    }
    ++found;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(sign * nb.history[q][k], it->second[k]);  // bitwise
  }
  EXPECT_EQ(found, before.size());
  // And the run goes on as without the extra build (up to the rounding of wrapped positions
  // and of a renumbered summation order).
  testing::expect_ok(a.run(100));
  testing::expect_ok(b.run(100));
  const auto sa = testing::slots_by_id(a.particles()), sb = testing::slots_by_id(b.particles());
  for (std::size_t id = 0; id < sa.size(); ++id)
    ASSERT_NEAR((a.particles().velocity[sa[id]] - b.particles().velocity[sb[id]]).norm(), 0.0, 1e-9)
        << "id " << id;
}

// Renumbering along the space-filling curve relabels, it does not change the physics: from the
// same state, a run that renumbers at every build follows the one that never does, particle by
// particle (by id), up to the rounding of a different summation order.
TEST(NeighborList, RenumberingKeepsThePhysics) {
  Simulation base(mixed_params(), mixed_state());
  testing::expect_ok(base.run(8000));
  SimulationOptions never, always;
  never.reorder_every = 0;
  always.reorder_every = 1;
  Simulation a(mixed_params(), base.state(), never);
  Simulation b(mixed_params(), base.state(), always);
  const std::uint64_t builds = b.rebuilds();
  testing::expect_ok(a.run(300));
  testing::expect_ok(b.run(300));
  ASSERT_GE(b.rebuilds(), builds + 2);
  EXPECT_EQ(a.last_step().contacts, b.last_step().contacts);
  const auto sa = testing::slots_by_id(a.particles()), sb = testing::slots_by_id(b.particles());
  std::size_t moved = 0;
  for (std::size_t id = 0; id < sa.size(); ++id) {
    moved += sa[id] != sb[id] ? 1 : 0;
    ASSERT_NEAR((a.particles().position[sa[id]] - b.particles().position[sb[id]]).norm(), 0.0,
                1e-12)
        << "id " << id;
    ASSERT_NEAR((a.particles().velocity[sa[id]] - b.particles().velocity[sb[id]]).norm(), 0.0, 1e-9)
        << "id " << id;
  }
  EXPECT_GT(moved, sa.size() / 2) << "the renumbering should have moved most slots";
}

// The same state bitwise, and the same contact forces, for any thread count (the forces stage
// picks its pieces from the thread count; test_force_pieces.cpp forces the cuts).
TEST(Determinism, BitwiseForOneTwoFourEightThreads) {
  std::vector<std::uint64_t> hashes;
  std::vector<std::vector<ContactRecord>> contacts;
  for (int threads : {1, 2, 4, 8}) {
    par::ThreadLimit limit(threads);
    Simulation sim(mixed_params(), mixed_state());
    testing::expect_ok(sim.run(9000));
    hashes.push_back(state_hash(sim.state()));
    contacts.push_back(sim.contacts());
    EXPECT_GT(sim.rebuilds(), 5u);
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
  EXPECT_EQ(hashes[0], hashes[3]);
  ASSERT_GT(contacts[0].size(), 50u);
  for (std::size_t t = 1; t < contacts.size(); ++t) {
    ASSERT_EQ(contacts[t].size(), contacts[0].size());
    for (std::size_t c = 0; c < contacts[0].size(); ++c) {
      EXPECT_EQ(contacts[t][c].i, contacts[0][c].i);
      EXPECT_EQ(contacts[t][c].j, contacts[0][c].j);
      EXPECT_EQ(contacts[t][c].normal_force, contacts[0][c].normal_force) << "contact " << c;
    }
  }
}

TEST(Determinism, ResumedRunIsBitwiseIdentical) {
  Simulation whole(mixed_params(), mixed_state());
  testing::expect_ok(whole.run(9000));
  Simulation first(mixed_params(), mixed_state());
  testing::expect_ok(first.run(8300));  // in the settling stage, mid neighbour list
  SimulationState saved = first.state();
  Simulation resumed(mixed_params(), std::move(saved));
  testing::expect_ok(resumed.run(700));
  EXPECT_EQ(resumed.step_count(), 9000u);
  EXPECT_EQ(state_hash(resumed.state()), state_hash(whole.state()));
}

}  // namespace
}  // namespace mgcd::dem
