// The forces stage over owned pieces against its reference twin (every pair stored, summed
// through the incidence): the same state bitwise for any cut into pieces and any thread count,
// under both damping laws, with and without friction, in a gas and in a bed.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/workloads.hpp"

namespace mgcd::dem {
namespace {

struct Scene {
  DemParams params;
  InitialState initial;
  std::uint64_t steps;
};

// 600 spheres R = 2 cm and 150 of R = 4 cm grown in the paper's box over 3000 steps with random
// initial velocities (a gas first, then a bed), then settling with friction: the sparse and the
// dense touching tests, the growing stage's damping term, several neighbour builds.
Scene growing_friction_scene() {
  Scene s;
  s.params.mu_pp = 0.5;
  s.params.mu_wall = 0.5;
  s.params.growing_steps = 3000;
  s.params.total_steps = 100000;
  s.initial = make_growing_state(binary_radii(150, 0.04, 600, 0.02), 3, binary_species(150, 600));
  workloads::Rng rng(9);
  for (std::size_t i = 0; i < s.initial.position.size(); ++i)
    s.initial.velocity.emplace_back(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
                                    rng.uniform(-0.5, 0.5));
  s.steps = 4500;
  return s;
}

// The peers' law (linear dashpot, per-pair eta) on the same kind of bed, frictionless.
Scene dashpot_scene() {
  Scene s = growing_friction_scene();
  s.params.damping = DampingModel::kLinearDashpot;
  s.params.restitution = 0.3;
  s.params.mu_pp = 0.0;
  return s;
}

struct Outcome {
  std::uint64_t hash = 0;
  std::vector<ContactRecord> contacts;
  StepStats last;
  std::size_t pieces = 0;
  std::uint64_t rebuilds = 0;
  std::uint64_t split_steps = 0;
};

Outcome run(const Scene& s, ForceStage stage, std::uint32_t pieces, int threads) {
  par::ThreadLimit limit(threads);
  SimulationOptions o;
  o.force_stage = stage;
  o.pieces = pieces;
  Simulation sim(s.params, s.initial, o);
  EXPECT_TRUE(sim.run(s.steps).ok());
  return {state_hash(sim.state()), sim.contacts(), sim.last_step(), sim.force_pieces(),
          sim.rebuilds(), sim.seconds().split_steps};
}

void expect_same(const Outcome& ref, const Outcome& got, const std::string& what) {
  EXPECT_EQ(got.hash, ref.hash) << what;
  EXPECT_EQ(got.last.contacts, ref.last.contacts) << what;
  EXPECT_EQ(got.last.kinetic_translational, ref.last.kinetic_translational) << what;
  EXPECT_EQ(got.last.kinetic_rotational, ref.last.kinetic_rotational) << what;
  EXPECT_EQ(got.last.max_overlap_ratio, ref.last.max_overlap_ratio) << what;
  ASSERT_EQ(got.contacts.size(), ref.contacts.size()) << what;
  for (std::size_t c = 0; c < ref.contacts.size(); ++c) {
    ASSERT_EQ(got.contacts[c].i, ref.contacts[c].i) << what;
    ASSERT_EQ(got.contacts[c].j, ref.contacts[c].j) << what;
    ASSERT_EQ(got.contacts[c].normal_force, ref.contacts[c].normal_force) << what << " #" << c;
  }
}

void check_every_cut(const Scene& s) {
  const Outcome ref = run(s, ForceStage::kGather, 0, 1);
  ASSERT_GT(ref.contacts.size(), 100u);
  ASSERT_GT(ref.rebuilds, 5u);
  expect_same(ref, run(s, ForceStage::kGather, 0, 4), "gather, 4 threads");
  for (int threads : {1, 2, 4, 8}) {
    for (std::uint32_t pieces : {1u, 2u, 3u, 7u}) {
      const Outcome o = run(s, ForceStage::kPieces, pieces, threads);
      EXPECT_EQ(o.pieces, pieces);  // 750 spheres: 8 leaves
      EXPECT_EQ(o.split_steps, pieces > 1 ? s.steps : 0u) << "steps counted as split";
      expect_same(ref, o,
                  std::to_string(pieces) + " pieces, " + std::to_string(threads) + " threads");
    }
  }
}

TEST(ForcePieces, EveryCutGivesTheGathersStateWithFriction) {
  check_every_cut(growing_friction_scene());
}

TEST(ForcePieces, EveryCutGivesTheGathersStateUnderTheDashpot) { check_every_cut(dashpot_scene()); }

// More pieces than leaves: the cut stops at one piece per leaf.
TEST(ForcePieces, NoMorePiecesThanLeaves) {
  Scene s = growing_friction_scene();
  s.steps = 10;
  const Outcome o = run(s, ForceStage::kPieces, 1000, 2);
  EXPECT_EQ(o.pieces, 8u);  // 750 halved three times: 8 leaves of 93 or 94
}

}  // namespace
}  // namespace mgcd::dem

namespace mgcd::dem {
namespace {

// The automatic cut (no pieces given) switches between one piece and one per thread as its
// probes find either faster (dem/src/cut_choice.hpp): the state stays the gather's bitwise,
// through the switches, for any thread count.
TEST(ForcePieces, TheAutomaticCutSwitchesMidRunAndChangesNothing) {
  Scene s = growing_friction_scene();
  s.initial = make_growing_state(binary_radii(500, 0.04, 2000, 0.02), 5, binary_species(500, 2000));
  workloads::Rng rng(13);
  for (std::size_t i = 0; i < s.initial.position.size(); ++i)
    s.initial.velocity.emplace_back(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
                                    rng.uniform(-0.5, 0.5));
  s.steps = 3200;
  const Outcome ref = run(s, ForceStage::kGather, 0, 1);
  for (int threads : {2, 4}) {
    par::ThreadLimit limit(threads);
    if (par::max_threads() < 2) GTEST_SKIP() << "one thread";
    Simulation sim(s.params, s.initial);
    std::vector<std::size_t> seen;
    for (std::uint64_t k = 0; k < s.steps; ++k) {
      (void)sim.step();
      ASSERT_FALSE(sim.status().end == RunEnd::kError) << sim.status().message;
      if (seen.empty() || seen.back() != sim.force_pieces()) seen.push_back(sim.force_pieces());
    }
    // The first probe runs one piece, then one per thread (2,500 spheres: at most 2 pieces),
    // and the probe every 2,048 steps starts on one piece again.
    ASSERT_GE(seen.size(), 3u) << threads << " threads";
    EXPECT_EQ(seen[0], 1u);
    EXPECT_EQ(seen[1], 2u);
    expect_same(ref,
                {state_hash(sim.state()), sim.contacts(), sim.last_step(), sim.force_pieces(),
                 sim.rebuilds()},
                "automatic cut, " + std::to_string(threads) + " threads");
  }
}

}  // namespace
}  // namespace mgcd::dem

namespace mgcd::dem {
namespace {

bool all_histories_zero(const SimulationState& s) {
  for (const Vec3d& h : s.neighbors.history)
    if (std::bit_cast<std::uint64_t>(h.x()) != 0 || std::bit_cast<std::uint64_t>(h.y()) != 0 ||
        std::bit_cast<std::uint64_t>(h.z()) != 0)
      return false;
  return true;
}

// Without friction every pass zeroes the pair histories it touches, so once all are +0.0 the
// kernel skips them (PairForces::history_zero). A frictionless run from a bed whose histories
// were set nonzero or to signed zeros takes the full path until its histories are +0.0 again,
// then the short one: after its first step they are all +0.0, and its state is bitwise that of
// the same run from the zeroed histories (which skips them from the start), on both force
// paths, through neighbour builds and renumberings.
TEST(ForcePieces, FrictionlessHistoriesStayZeroWithoutBeingRead) {
  for (const bool dashpot : {true, false}) {
    Scene s = dashpot ? dashpot_scene() : growing_friction_scene();
    s.params.mu_pp = 0.0;
    Simulation first(s.params, s.initial);
    ASSERT_TRUE(first.run(3500).ok());
    const SimulationState bed = first.state();
    ASSERT_TRUE(all_histories_zero(bed));
    ASSERT_GT(bed.neighbors.history.size(), 1000u);
    SimulationState dirty = bed;
    // Some nonzero, some signed zeros (what a renumbering leaves: it negates the histories of
    // the pairs it turns round).
    for (std::size_t q = 0; q < dirty.neighbors.history.size(); ++q)
      dirty.neighbors.history[q] = q % 3 == 0
                                       ? Vec3d(-0.0, 0.0, -0.0)
                                       : Vec3d(1e-6 * static_cast<double>(q % 7 + 1), -2e-7, -0.0);
    for (const ForceStage stage : {ForceStage::kGather, ForceStage::kPieces}) {
      const std::string what = std::string(dashpot ? "dashpot, " : "hysteretic, ") +
                               (stage == ForceStage::kGather ? "gather" : "pieces");
      par::ThreadLimit limit(2);
      SimulationOptions o;
      o.force_stage = stage;
      o.pieces = stage == ForceStage::kPieces ? 2 : 0;
      o.reorder_every = 2;  // (every other build renumbers)
      Simulation clean(s.params, bed, o), from_dirty(s.params, dirty, o);
      (void)clean.step();
      (void)from_dirty.step();
      EXPECT_TRUE(all_histories_zero(from_dirty.state())) << what;
      EXPECT_EQ(state_hash(from_dirty.state()), state_hash(clean.state())) << what;
      ASSERT_TRUE(clean.run(1000).ok()) << what;
      ASSERT_TRUE(from_dirty.run(1000).ok()) << what;
      EXPECT_GT(clean.rebuilds(), 3u) << what;
      EXPECT_TRUE(all_histories_zero(clean.state())) << what;
      EXPECT_EQ(state_hash(from_dirty.state()), state_hash(clean.state())) << what;
    }
  }
}

}  // namespace
}  // namespace mgcd::dem
