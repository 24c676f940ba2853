// Migration, ghosts and the local neighbour list against the one-process run of the same state:
// every particle arrives bit for bit at the owner of its centre; the ghosts are exactly the
// particles within the shell (the brute-force set); the list a rank builds over its owned and
// ghost particles in global slot order is the one-process list (pairs, images, carried
// histories) for every pair with an owned end; and one step on that local state gives every
// owned particle the one-process step bit for bit (the summation order is the global slot
// order); after the halo is pruned to the ghosts a rank reads, the updates write exactly those.
// At 1, 2, 3 and 4 ranks, on the auto grid and on z layers.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <map>
#include <set>
#include <stdexcept>

#include "../common/dem_scenes.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/dist/global_decisions.hpp"
#include "mgcd/dist/migrate.hpp"

namespace mgcd::dist {
namespace {

using dem::Vec3d;

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same_bits(const Vec3d& a, const Vec3d& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

struct Reference {
  dem::DemParams params;
  dem::SimulationState before;  // a state whose next step does not rebuild the list
  dem::SimulationState after;   // the one-process step from it
};

// 150 spheres of 4 cm and 600 of 2 cm grown with random velocities and friction, then settling:
// contacts with tangential histories, wall contacts, several builds and renumberings.
const Reference& reference() {
  static const Reference ref = [] {
    Reference r;
    r.params.mu_pp = 0.5;
    r.params.growing_steps = 3000;
    r.params.total_steps = 100000;
    dem::Simulation sim(r.params, testing::moving_binary_bed(150, 0.04, 600, 0.02, 3, 9));
    if (!sim.run(3200).ok()) throw std::runtime_error(sim.status().message);
    for (;;) {
      dem::SimulationState s = sim.state();
      if (!sim.step().ok()) throw std::runtime_error(sim.status().message);
      if (!sim.last_step().rebuilt) {
        r.before = std::move(s);
        r.after = sim.state();
        return r;
      }
    }
  }();
  return ref;
}

// The whole state as one bundle (global slot = slot), every history filed.
Bundle whole(const dem::SimulationState& s) {
  Bundle b;
  b.particles = s.particles;
  b.wall_history = s.wall_history;
  b.ref_position = s.neighbors.ref_position;
  b.ref_radius = s.neighbors.ref_radius;
  for (std::size_t k = 0; k < s.particles.size(); ++k) b.global_slot.push_back(k);
  file_histories(b, s.neighbors, std::vector<std::uint8_t>(b.size(), 1));
  return b;
}

// The shell width: the largest listed reach of the last build.
double shell(const dem::SimulationState& s, double skin) {
  double l = 0.0;
  for (double r : s.neighbors.ref_radius) l = std::max(l, r);
  return 2.0 * l + skin;
}

std::vector<GridDims> grids(const Comm& c, const PackingBox& box) {
  return {auto_dims(box, c.size()), GridDims{1, 1, c.size()}};
}

// Every rank's owned particles, scattered from rank 0 (the others start empty).
Bundle scatter(const Comm& c, const BrickGrid& g, const dem::SimulationState& s) {
  return migrate(c, g, c.rank() == 0 ? whole(s) : Bundle{});
}

void expect_same_particle(const Bundle& a, std::size_t i, const Bundle& b, std::size_t j) {
  const dem::ParticleStore &p = a.particles, &q = b.particles;
  EXPECT_EQ(a.global_slot[i], b.global_slot[j]);
  EXPECT_EQ(p.id[i], q.id[j]);
  EXPECT_EQ(p.species[i], q.species[j]);
  for (const auto m :
       {&dem::ParticleStore::position, &dem::ParticleStore::velocity, &dem::ParticleStore::omega,
        &dem::ParticleStore::force, &dem::ParticleStore::torque})
    EXPECT_TRUE(same_bits((p.*m)[i], (q.*m)[j])) << "slot " << a.global_slot[i];
  for (const auto m : {&dem::ParticleStore::radius, &dem::ParticleStore::inv_mass,
                       &dem::ParticleStore::inv_inertia, &dem::ParticleStore::target_radius,
                       &dem::ParticleStore::mass, &dem::ParticleStore::inertia})
    EXPECT_TRUE(same_bits((p.*m)[i], (q.*m)[j])) << "slot " << a.global_slot[i];
  EXPECT_TRUE(same_bits(a.wall_history[i], b.wall_history[j]));
}

TEST(Migrate, EveryParticleArrivesAtItsOwnerBitForBit) {
  const Comm c = Comm::world();
  const dem::SimulationState& s = reference().before;
  const Bundle all = whole(s);
  for (const GridDims d : grids(c, s.box)) {
    const BrickGrid g(s.box, d);
    const Bundle owned = scatter(c, g, s);
    for (std::size_t k = 0; k < owned.size(); ++k)
      EXPECT_EQ(g.owner(owned.particles.position[k]), c.rank());
    EXPECT_TRUE(std::is_sorted(owned.global_slot.begin(), owned.global_slot.end()));
    // Gathered back from every rank: the whole state, histories included.
    Bytes mine;
    for (std::size_t k = 0; k < owned.size(); ++k) pack(owned, k, mine);
    Bundle back;
    unpack(c.allgather(mine), back);
    (void)sort_by_slot(back);
    ASSERT_EQ(back.size(), all.size());
    for (std::size_t k = 0; k < all.size(); ++k) expect_same_particle(back, k, all, k);
    EXPECT_EQ(back.history_start, all.history_start);
    EXPECT_EQ(back.history_partner, all.history_partner);
    for (std::size_t h = 0; h < all.history.size(); ++h)
      EXPECT_TRUE(same_bits(back.history[h], all.history[h]));
    EXPECT_GT(all.history.size(), 100u);  // the scene has contacts with springs
  }
}

// The ghosts under shell width widths[g] for global slot g are exactly the brute-force set, bit
// for bit, and hold every listed partner of every owned particle. Returns the ghosts held here.
std::size_t expect_ghosts_within(const Comm& c, const BrickGrid& g, const dem::SimulationState& s,
                                 const std::vector<double>& widths) {
  const Bundle owned = scatter(c, g, s);
  std::vector<double> mine;
  for (std::uint64_t k : owned.global_slot) mine.push_back(widths[k]);
  HaloPlan plan;
  const Bundle ghosts = gather_ghosts(c, g, owned, mine, plan);
  std::vector<std::uint64_t> brute;
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const Vec3d& x = s.particles.position[k];
    if (g.owner(x) != c.rank() && g.distance(x, c.rank()) <= widths[k]) brute.push_back(k);
  }
  EXPECT_EQ(ghosts.global_slot, brute);
  for (std::size_t k = 0; k < ghosts.size(); ++k)
    expect_same_particle(ghosts, k, whole(s), ghosts.global_slot[k]);
  // Every listed partner of an owned particle is here.
  const LocalView v = merge_local(owned, ghosts);
  std::set<std::uint64_t> here(v.local.global_slot.begin(), v.local.global_slot.end());
  std::size_t missing = 0;
  for (const Pair& pr : s.neighbors.pairs) {
    const bool own_i = g.owner(s.particles.position[pr.i]) == c.rank();
    const bool own_j = g.owner(s.particles.position[pr.j]) == c.rank();
    if ((own_i && !here.count(pr.j)) || (own_j && !here.count(pr.i))) ++missing;
  }
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(c.sum(std::uint64_t{owned.size()}), s.particles.size());
  return ghosts.size();
}

TEST(Migrate, GhostsAreExactlyTheParticlesWithinTheShell) {
  const Comm c = Comm::world();
  const dem::SimulationState& s = reference().before;
  const std::vector<double> w(s.particles.size(), shell(s, reference().params.skin));
  for (const GridDims d : grids(c, s.box)) {
    const std::size_t held = expect_ghosts_within(c, BrickGrid(s.box, d), s, w);
    if (c.size() > 1) {
      EXPECT_GT(c.sum(std::uint64_t{held}), 0u);
    }
  }
}

// RankPartition::distribute's shells: particle k within its listed radius plus its distance
// from the last build's reference position, plus the largest of those, plus the skin (the
// state moved since its last build). Every listed partner is held, with fewer ghosts than one
// width for all on this binary bed.
TEST(Migrate, PerParticleShellsHoldEveryListedPartnerWithFewerGhosts) {
  const Comm c = Comm::world();
  const dem::SimulationState& s = reference().before;
  const double skin = reference().params.skin;
  std::vector<double> reach;
  double moved = 0.0;
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const double d = (s.particles.position[k] - s.neighbors.ref_position[k]).norm();
    moved = std::max(moved, d);
    reach.push_back(s.neighbors.ref_radius[k] + d);
  }
  ASSERT_GT(moved, 0.0);  // the state is between builds
  const double largest = *std::max_element(reach.begin(), reach.end());
  std::vector<double> w;
  for (double r : reach) w.push_back((r + largest + skin) * (1.0 + 1e-9));
  const std::vector<double> uniform(s.particles.size(), shell(s, skin));
  for (const GridDims d : grids(c, s.box)) {
    const BrickGrid g(s.box, d);
    const std::uint64_t per_particle = c.sum(std::uint64_t{expect_ghosts_within(c, g, s, w)});
    const std::uint64_t one_width = c.sum(std::uint64_t{expect_ghosts_within(c, g, s, uniform)});
    if (c.size() > 1) {
      EXPECT_GT(per_particle, 0u);
      EXPECT_LT(per_particle, one_width);
    }
  }
}

// A pair of the local list over global slots, for comparison with the one-process list.
struct GlobalPair {
  std::uint64_t i, j;
  std::array<std::int8_t, 3> shift;
  Vec3d h;
};

TEST(Migrate, TheLocalListIsTheOneProcessListForOwnedParticles) {
  const Comm c = Comm::world();
  const Reference& ref = reference();
  const dem::SimulationState& s = ref.before;
  const std::size_t n = s.particles.size();
  const dem::SpeedMargins margins;
  // One process: a build from this state, histories carried.
  dem::ParticleStore serial_p = s.particles;
  dem::NeighborState serial_nb = s.neighbors;
  dem::NeighborList serial_list;
  ASSERT_EQ(serial_list.rebuild(serial_p, s.box, ref.params.skin, serial_nb, margins), "");
  for (const GridDims d : grids(c, s.box))
    for (const int shells : {0, 1, 2}) {
      const bool per_particle = shells > 0;
      SCOPED_TRACE(shells == 0   ? "one shell width"
                   : shells == 1 ? "per-particle shells"
                                 : "the ghost rule (brick shell to the cut, big spheres apart)");
      const BrickGrid g(s.box, d);
      const Bundle owned = scatter(c, g, s);
      // The margins' reference speed from every rank's owned speeds.
      std::vector<double> speeds;
      for (std::size_t k = 0; k < owned.size(); ++k)
        speeds.push_back(owned.particles.velocity[k].norm());
      const double v_ref = global_kth_smallest(c, speeds, quantile_rank(margins.quantile, n));
      // RankPartition::rebuild's shells: the listed radius this build gives, plus the largest one
      // on any rank, plus the skin.
      std::vector<double> w(owned.size(), shell(s, ref.params.skin));
      std::vector<double> listed;
      if (per_particle) {
        for (std::size_t k = 0; k < owned.size(); ++k) {
          const double r = owned.particles.radius[k];
          listed.push_back(r + dem::speed_margin(owned.particles.velocity[k].norm(), r, v_ref,
                                                 ref.params.skin, margins, s.box));
        }
        const double largest =
            c.max(listed.empty() ? 0.0 : *std::max_element(listed.begin(), listed.end()));
        for (std::size_t k = 0; k < owned.size(); ++k)
          w[k] = (listed[k] + largest + ref.params.skin) * (1.0 + 1e-9);
      }
      HaloPlan plan;
      GhostTargets targets;
      if (shells == 2) {
        const std::span<const Vec3d> x(owned.particles.position);
        ghost_targets(c, g, make_ghost_rule(c, x, listed, ref.params.skin), x, listed, targets);
      }
      LocalView v = merge_local(owned, shells == 2 ? gather_ghosts(c, owned, targets, plan)
                                                   : gather_ghosts(c, g, owned, w, plan));
      dem::NeighborList list;
      list.set_reference_speed(v_ref);
      dem::NeighborState nb;
      ASSERT_EQ(list.rebuild(v.local.particles, s.box, ref.params.skin, nb, margins), "");
      apply_histories(v.local, nb);
      const auto slot = [&](std::uint32_t k) { return v.local.global_slot[k]; };
      std::vector<std::array<std::uint64_t, 2>> got;
      for (std::size_t q = 0; q < nb.pairs.size(); ++q) {
        const Pair& pr = nb.pairs[q];
        if (!v.is_owned[pr.i] && !v.is_owned[pr.j]) continue;
        got.push_back({slot(pr.i), slot(pr.j)});
      }
      std::size_t expected = 0, wrong = 0;
      std::map<std::array<std::uint64_t, 2>, std::size_t> at;
      for (std::size_t q = 0; q < nb.pairs.size(); ++q)
        at[{slot(nb.pairs[q].i), slot(nb.pairs[q].j)}] = q;
      for (std::size_t q = 0; q < serial_nb.pairs.size(); ++q) {
        const Pair& pr = serial_nb.pairs[q];
        if (g.owner(serial_p.position[pr.i]) != c.rank() &&
            g.owner(serial_p.position[pr.j]) != c.rank())
          continue;
        ++expected;
        const auto it = at.find({pr.i, pr.j});
        if (it == at.end()) {
          ++wrong;
          continue;
        }
        const Pair& lp = nb.pairs[it->second];
        if (lp.shift != pr.shift || !same_bits(nb.history[it->second], serial_nb.history[q]) ||
            !same_bits(nb.ref_radius[lp.i], serial_nb.ref_radius[pr.i]) ||
            !same_bits(v.local.particles.position[lp.i], serial_p.position[pr.i]))
          ++wrong;
      }
      EXPECT_EQ(got.size(), expected);
      EXPECT_EQ(wrong, 0u);
      EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
      EXPECT_EQ(c.sum(std::uint64_t{expected}) >= serial_nb.pairs.size(), true);
    }
}

// The one-process list restricted to the particles of a rank, over its local slots.
dem::NeighborState restrict_list(const dem::SimulationState& s, const LocalView& v) {
  std::vector<std::int64_t> local(s.particles.size(), -1);
  for (std::size_t k = 0; k < v.local.size(); ++k)
    local[v.local.global_slot[k]] = static_cast<std::int64_t>(k);
  dem::NeighborState nb;
  for (std::size_t q = 0; q < s.neighbors.pairs.size(); ++q) {
    Pair pr = s.neighbors.pairs[q];
    if (local[pr.i] < 0 || local[pr.j] < 0) continue;
    pr.i = static_cast<std::uint32_t>(local[pr.i]);
    pr.j = static_cast<std::uint32_t>(local[pr.j]);
    nb.pairs.push_back(pr);
    nb.history.push_back(s.neighbors.history[q]);
  }
  for (std::uint64_t g : v.local.global_slot) {
    nb.ref_position.push_back(s.neighbors.ref_position[g]);
    nb.ref_radius.push_back(s.neighbors.ref_radius[g]);
  }
  nb.builds = s.neighbors.builds;
  nb.detector_pairs = s.neighbors.detector_pairs;
  return nb;
}

TEST(Migrate, AStepOnTheLocalStateIsTheOneProcessStepForOwnedParticles) {
  const Comm c = Comm::world();
  const Reference& ref = reference();
  const dem::SimulationState& s = ref.before;
  const Bundle after = whole(ref.after);
  for (const GridDims d : grids(c, s.box)) {
    const BrickGrid g(s.box, d);
    const Bundle owned = scatter(c, g, s);
    HaloPlan plan;
    const LocalView v =
        merge_local(owned, gather_ghosts(c, g, owned, shell(s, ref.params.skin), plan));
    dem::SimulationState local;
    local.step = s.step;
    local.box = s.box;
    local.particles = v.local.particles;
    local.wall_history = v.local.wall_history;
    local.neighbors = restrict_list(s, v);
    dem::Simulation sim(ref.params, std::move(local));
    (void)sim.step();
    EXPECT_FALSE(sim.last_step().rebuilt);
    Bundle mine;
    mine.particles = sim.particles();
    mine.wall_history = sim.state().wall_history;
    mine.global_slot = v.local.global_slot;
    mine.history_start.assign(mine.size() + 1, 0);
    for (std::uint32_t k : v.owned_at) expect_same_particle(mine, k, after, mine.global_slot[k]);
    // And the springs of every pair with an owned end.
    std::size_t wrong = 0;
    const dem::NeighborState& nb = sim.state().neighbors;
    for (std::size_t q = 0; q < nb.pairs.size(); ++q) {
      const Pair& pr = nb.pairs[q];
      if (!v.is_owned[pr.i] && !v.is_owned[pr.j]) continue;
      const Vec3d* h = after.find_history(v.local.global_slot[pr.i], v.local.particles.id[pr.j]);
      wrong += same_bits(h != nullptr ? *h : Vec3d::Zero(), nb.history[q]) ? 0 : 1;
    }
    EXPECT_EQ(wrong, 0u);
  }
}

TEST(Migrate, APrunedHaloUpdatesExactlyTheGhostsRead) {
  const Comm c = Comm::world();
  const dem::SimulationState& s = reference().before;
  // Every owner moves its particles by an amount of their global slot; a rank reads two ghosts
  // of three.
  const auto moved = [&](std::uint64_t slot) -> Vec3d {
    return s.particles.position[slot] + Vec3d(1e-6 * static_cast<double>(slot), 0.0, 1e-3);
  };
  for (const GridDims d : grids(c, s.box)) {
    const BrickGrid g(s.box, d);
    const Bundle owned = scatter(c, g, s);
    HaloPlan plan;
    const LocalView v =
        merge_local(owned, gather_ghosts(c, g, owned, shell(s, reference().params.skin), plan));
    std::vector<std::uint8_t> read(v.ghost_at.size());
    std::uint64_t reads = 0;
    for (std::size_t q = 0; q < read.size(); ++q) {
      read[q] = v.local.global_slot[v.ghost_at[q]] % 3 != 0;
      reads += read[q];
    }
    prune_halo(c, plan, read);
    EXPECT_EQ(plan.updated.size(), reads);
    dem::ParticleStore local = v.local.particles;
    for (std::uint32_t k : v.owned_at) local.position[k] = moved(v.local.global_slot[k]);
    const std::uint64_t sent = update_ghosts(c, plan, v.owned_at, v.ghost_at, local, false);
    EXPECT_EQ(c.sum(sent), c.sum(reads) * halo_bytes(false)) << "only the records read travel";
    std::size_t wrong = 0;
    for (std::size_t q = 0; q < read.size(); ++q) {
      const std::uint32_t k = v.ghost_at[q];
      const Vec3d want = read[q] ? moved(v.local.global_slot[k]) : v.local.particles.position[k];
      wrong += same_bits(local.position[k], want) ? 0 : 1;
    }
    EXPECT_EQ(wrong, 0u) << "a ghost read keeps its owner's data, one not read its build's";
    if (c.size() > 1) {
      EXPECT_GT(c.sum(reads), 0u);
    }
    std::vector<std::uint8_t> short_flags(read.empty() ? 0 : read.size() - 1);
    if (!read.empty() && !plan.updated.empty() && plan.updated.back() + 1 == read.size()) {
      HaloPlan copy = plan;
      EXPECT_THROW(prune_halo(c, copy, short_flags), std::invalid_argument);
    }
  }
}

}  // namespace
}  // namespace mgcd::dist
