#include "rank_partition.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "mgcd/dist/global_decisions.hpp"
#include "mgcd/dist/global_order.hpp"

namespace mgcd::dist {

namespace {

// The ghosts of a build: the rule from every rank's reaches (ghost_rule.hpp), the owned
// particles' targets under it, and the gather.
Bundle ghosts_of(const Comm& comm, const BrickGrid& grid, const Bundle& owned,
                 const std::vector<double>& reach, double skin, HaloPlan& plan,
                 std::uint64_t* bytes_sent) {
  const std::span<const dem::Vec3d> x(owned.particles.position);
  const GhostRule rule = make_ghost_rule(comm, x, reach, skin);
  GhostTargets targets;
  ghost_targets(comm, grid, rule, x, reach, targets);
  return gather_ghosts(comm, owned, targets, plan, bytes_sent);
}

// Per ghost (ghost_at's order), whether a listed pair reads it: only those get the per-step
// updates (prune_halo).
std::vector<std::uint8_t> ghosts_read(const dem::NeighborState& nb,
                                      const std::vector<std::uint8_t>& owned,
                                      const std::vector<std::uint32_t>& ghost_at) {
  std::vector<std::uint8_t> read(owned.size(), 0);
  for (const Pair& pr : nb.pairs) {
    read[pr.i] |= owned[pr.i] == 0;
    read[pr.j] |= owned[pr.j] == 0;
  }
  std::vector<std::uint8_t> out(ghost_at.size());
  for (std::size_t g = 0; g < ghost_at.size(); ++g) out[g] = read[ghost_at[g]];
  return out;
}

// A pair of the whole list, as gathered.
struct PairRecord {
  std::uint64_t i = 0, j = 0;
  std::array<std::int8_t, 3> shift{};
  std::array<double, 3> h{};
};

}  // namespace

StateHead broadcast_head(const Comm& comm, const dem::SimulationState& whole) {
  StateHead mine;
  if (comm.rank() == 0)
    mine = {whole.step, whole.neighbors.builds, whole.neighbors.detector_pairs,
            whole.particles.size(), whole.box};
  const std::vector<StateHead> all = comm.allgather_values(std::span<const StateHead>(&mine, 1));
  return all.front();
}

std::string agree(const Comm& comm, const std::string& mine) { return comm.agree(mine).message; }

void RankPartition::adopt(const LocalView& v) {
  owned_ = v.is_owned;
  slot_ = v.local.global_slot;
  owned_at_ = v.owned_at;
  ghost_at_ = v.ghost_at;
}

namespace {

// Adds the seconds spent in collectives during its life to `into`.
class CollectiveLap {
 public:
  explicit CollectiveLap(double& into) noexcept
      : into_(into), start_(Comm::seconds_in_collectives()) {}
  ~CollectiveLap() { into_ += Comm::seconds_in_collectives() - start_; }
  CollectiveLap(const CollectiveLap&) = delete;
  CollectiveLap& operator=(const CollectiveLap&) = delete;

 private:
  double& into_;
  double start_;
};

}  // namespace

void RankPartition::refresh_ghosts(dem::ParticleStore& p, bool radii) {
  const CollectiveLap lap(stats.in_collectives.ghosts);
  stats.ghost_bytes += update_ghosts(comm_, plan_, owned_at_, ghost_at_, p, radii);
  ++stats.steps;
  stats.ghost_steps += ghost_at_.size();
  stats.owned_steps += owned_at_.size();
}

std::array<double, 2> RankPartition::top_two(std::array<double, 2> mine) {
  const CollectiveLap lap(stats.in_collectives.rebuild_test);
  const TopTwo t = global_top_two(comm_, TopTwo{mine[0], mine[1]});
  return {t.first, t.second};
}

dem::RankTally RankPartition::reduce(const dem::RankTally& mine) {
  const CollectiveLap lap(stats.in_collectives.figures);
  const Bytes all = comm_.allgather_same(std::as_bytes(std::span<const dem::RankTally>(&mine, 1)));
  dem::RankTally t;
  for (std::size_t r = 0; r < all.size() / sizeof(dem::RankTally); ++r) {
    dem::RankTally one;
    std::memcpy(&one, all.data() + r * sizeof(dem::RankTally), sizeof one);
    t = dem::RankTally::join(t, one);
  }
  return t;
}

void RankPartition::balance() {
  if (!balance_.enabled || comm_.size() == 1) return;
  const auto now = std::chrono::steady_clock::now();
  const double in_collectives = Comm::seconds_in_collectives();
  double busy = 0.0;
  if (timed_)
    busy =
        std::chrono::duration<double>(now - since_).count() - (in_collectives - collectives_since_);
  const auto r = static_cast<std::size_t>(comm_.rank());
  if (r < balance_.test_seconds_per_particle.size())
    busy = balance_.test_seconds_per_particle[r] * static_cast<double>(owned_at_.size());
  busy = std::max(0.0, busy);
  const std::vector<double> all = comm_.allgather_values(std::span<const double>(&busy, 1));
  const bool first = !timed_;
  timed_ = true;
  since_ = std::chrono::steady_clock::now();
  collectives_since_ = Comm::seconds_in_collectives();
  if (first) return;  // (from the start to the first build: the start-up, not the steps)
  double sum = 0.0, most = 0.0;
  for (double b : all) {
    sum += b;
    most = std::max(most, b);
  }
  const double mean = sum / static_cast<double>(all.size());
  if (!(mean > 0.0) || most <= balance_.threshold * mean) return;
  // Each axis with several slabs: its slabs' seconds (every rank of a slab summed). Every
  // rank computes the same cuts from the same gathered seconds.
  const GridDims& d = grid_.dims();
  for (int a = 0; a < 3; ++a) {
    const auto n = static_cast<std::size_t>(d[static_cast<std::size_t>(a)]);
    if (n < 2) continue;
    std::vector<double> slab(n, 0.0);
    for (int q = 0; q < comm_.size(); ++q)
      slab[static_cast<std::size_t>(grid_.brick_of_rank(q)[static_cast<std::size_t>(a)])] +=
          all[static_cast<std::size_t>(q)];
    grid_.set_cuts(a, balanced_cuts(grid_.cuts(a), slab, balance_.step, balance_.min_share));
  }
  ++stats.balances;
}

std::string RankPartition::rebuild(dem::SimulationState& s, dem::NeighborList& list, double skin,
                                   const dem::SpeedMargins& margins, bool renumber) {
  const CollectiveLap in_collectives(stats.in_collectives.builds);
  auto t = std::chrono::steady_clock::now();
  auto lap = [&t](double& into) {
    const auto now = std::chrono::steady_clock::now();
    into += std::chrono::duration<double>(now - t).count();
    t = now;
  };
  // The renumbering's frame, from the list before it is filed away.
  const dem::MortonFrame frame =
      renumber ? global_frame(comm_, s.particles, s.box, s.neighbors.pairs, slot_, owned_)
               : dem::MortonFrame{};
  // The owned particles, each with the springs of its pairs.
  Bundle local;
  local.particles = std::move(s.particles);
  local.wall_history = std::move(s.wall_history);
  local.global_slot = slot_;
  local.ref_position = std::move(s.neighbors.ref_position);
  local.ref_radius = std::move(s.neighbors.ref_radius);
  file_histories(local, s.neighbors, owned_);
  lap(stats.build.file);
  if (renumber) {
    std::vector<dem::Vec3d> x(owned_at_.size());
    std::vector<std::uint64_t> slot(owned_at_.size()), renumbered;
    for (std::size_t q = 0; q < owned_at_.size(); ++q) {
      x[q] = local.particles.position[owned_at_[q]];
      slot[q] = local.global_slot[owned_at_[q]];
    }
    global_renumber(comm_, s.box, frame, x, slot, renumbered);
    for (std::size_t q = 0; q < owned_at_.size(); ++q)
      local.global_slot[owned_at_[q]] = renumbered[q];
  }
  balance();
  // (The owned particles go from the local store itself; its ghosts stay behind.)
  const Bundle owned = migrate(comm_, grid_, local, owned_at_, &stats.migrate_bytes);
  lap(stats.build.migrate);

  // The margins' reference speed over all ranks (NeighborList::reference_speed's rules).
  const std::uint64_t n = comm_.sum(std::uint64_t{owned.size()});
  double v_ref = -1.0;
  std::vector<double> speed(owned.size());
  for (std::size_t k = 0; k < owned.size(); ++k) {
    const double v = owned.particles.velocity[k].norm();
    speed[k] = std::isfinite(v) ? v : 0.0;
  }
  if (margins.quantile > 0.0 && margins.quantile < 1.0 && margins.max_ratio > 1.0 && n >= 2)
    v_ref = global_kth_smallest(comm_, speed, quantile_rank(margins.quantile, n));
  // The listed radii this build gives (NeighborList::rebuild's), as the shell's reaches.
  std::vector<double> listed(owned.size());
  for (std::size_t k = 0; k < owned.size(); ++k) {
    const double r = owned.particles.radius[k];
    listed[k] =
        r + dem::speed_margin(owned.particles.velocity[k].norm(), r, v_ref, skin, margins, s.box);
  }
  const Bundle ghosts = ghosts_of(comm_, grid_, owned, listed, skin, plan_, &stats.migrate_bytes);
  lap(stats.build.ghosts);
  LocalView v = merge_local(owned, ghosts);
  adopt(v);
  s.particles = std::move(v.local.particles);
  s.wall_history = std::move(v.local.wall_history);
  lap(stats.build.merge);
  s.neighbors.pairs.clear();
  s.neighbors.history.clear();
  list.set_reference_speed(v_ref);
  list.set_pair_mask(owned_);  // (a pair of two ghosts gives no force this rank keeps)
  std::string e = list.rebuild(s.particles, s.box, skin, s.neighbors, margins);
  lap(stats.build.list);
  if (e.empty()) apply_histories(v.local, s.particles.id, s.neighbors);
  e = agree(comm_, e);
  if (e.empty()) prune_halo(comm_, plan_, ghosts_read(s.neighbors, owned_, ghost_at_));
  lap(stats.build.apply);
  return e;
}

dem::SimulationState RankPartition::distribute(const dem::SimulationState& whole, double skin) {
  const StateHead head = broadcast_head(comm_, whole);
  std::string problem;
  Bundle all;
  if (comm_.rank() == 0) {
    const dem::ParticleStore& p = whole.particles;
    std::vector<std::uint64_t> ids = p.id;
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      problem = "a distributed run needs unique particle ids (the pair histories travel by id)";
    if (whole.neighbors.builds == 0 || whole.neighbors.ref_position.size() != p.size())
      problem = "a distributed run starts from a state with a built neighbour list";
    if (problem.empty()) {
      all.particles = p;
      all.wall_history = whole.wall_history;
      all.ref_position = whole.neighbors.ref_position;
      all.ref_radius = whole.neighbors.ref_radius;
      for (std::size_t k = 0; k < p.size(); ++k) all.global_slot.push_back(k);
      all.history_start.assign(p.size() + 1, 0);
      file_histories(all, whole.neighbors, std::vector<std::uint8_t>(p.size(), 1));
    }
  }
  problem = agree(comm_, problem);
  if (!problem.empty()) throw std::invalid_argument(problem);
  const Bundle owned = migrate(comm_, grid_, all, &stats.migrate_bytes);
  // The last build listed its pairs at the reference positions and radii; a particle has moved
  // since by |x - x_ref| (positions are wrapped only at builds), so its reach from where it is
  // now is its listed radius plus that distance.
  std::vector<double> reach(owned.size());
  for (std::size_t k = 0; k < owned.size(); ++k)
    reach[k] = owned.ref_radius[k] + (owned.particles.position[k] - owned.ref_position[k]).norm();
  const Bundle ghosts = ghosts_of(comm_, grid_, owned, reach, skin, plan_, &stats.migrate_bytes);
  const LocalView v = merge_local(owned, ghosts);
  adopt(v);

  dem::SimulationState s;
  s.step = head.step;
  s.box = head.box;
  s.particles = v.local.particles;
  s.wall_history = v.local.wall_history;
  // The last build's list over these particles: its boxes again (reference positions, listed
  // radii, no margins on top), so the same pairs and images as the build found.
  dem::ParticleStore boxes;
  boxes.resize(v.local.size());
  boxes.position = v.local.ref_position;
  boxes.radius = v.local.ref_radius;
  dem::NeighborList relist;
  relist.set_reference_speed(-1.0);
  relist.set_pair_mask(owned_);
  if (std::string e = agree(comm_, relist.rebuild(boxes, s.box, skin, s.neighbors)); !e.empty())
    throw std::invalid_argument(e);
  s.neighbors.ref_position = v.local.ref_position;
  s.neighbors.ref_radius = v.local.ref_radius;
  s.neighbors.builds = head.builds;
  s.neighbors.detector_pairs = head.detector_pairs;
  apply_histories(v.local, s.neighbors);
  prune_halo(comm_, plan_, ghosts_read(s.neighbors, owned_, ghost_at_));
  return s;
}

dem::SimulationState RankPartition::gather(const dem::SimulationState& s, bool to_root) const {
  Bundle mine;
  Bundle local;
  local.particles = s.particles;
  local.wall_history = s.wall_history;
  local.global_slot = slot_;
  local.ref_position = s.neighbors.ref_position;
  local.ref_radius = s.neighbors.ref_radius;
  local.history_start.assign(local.size() + 1, 0);
  Bytes packed;
  for (std::uint32_t k : owned_at_) pack(local, k, packed);
  std::vector<PairRecord> pairs;
  for (std::size_t q = 0; q < s.neighbors.pairs.size(); ++q) {
    const Pair& pr = s.neighbors.pairs[q];
    if (!owned_[pr.i]) continue;
    const dem::Vec3d& h = s.neighbors.history[q];
    pairs.push_back({slot_[pr.i], slot_[pr.j], pr.shift, {h.x(), h.y(), h.z()}});
  }
  const std::span<const std::byte> pair_bytes = std::as_bytes(std::span(pairs));
  const Bytes particle_bytes = to_root ? comm_.gather(packed) : comm_.allgather(packed);
  const Bytes all_pair_bytes = to_root ? comm_.gather(pair_bytes) : comm_.allgather(pair_bytes);
  const std::uint64_t detector_pairs = comm_.sum(s.neighbors.detector_pairs);
  if (to_root && comm_.rank() != 0) return {};
  Bundle all;
  unpack(particle_bytes, all);
  (void)sort_by_slot(all);
  std::vector<PairRecord> all_pairs(all_pair_bytes.size() / sizeof(PairRecord));
  if (!all_pairs.empty())
    std::memcpy(all_pairs.data(), all_pair_bytes.data(), all_pairs.size() * sizeof(PairRecord));
  std::sort(all_pairs.begin(), all_pairs.end(), [](const PairRecord& a, const PairRecord& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  dem::SimulationState w;
  w.step = s.step;
  w.box = s.box;
  w.particles = std::move(all.particles);
  w.wall_history = std::move(all.wall_history);
  w.neighbors.ref_position = std::move(all.ref_position);
  w.neighbors.ref_radius = std::move(all.ref_radius);
  w.neighbors.builds = s.neighbors.builds;
  w.neighbors.detector_pairs = detector_pairs;
  for (const PairRecord& r : all_pairs) {
    Pair pr;
    pr.i = static_cast<std::uint32_t>(r.i);
    pr.j = static_cast<std::uint32_t>(r.j);
    pr.shift = r.shift;
    w.neighbors.pairs.push_back(pr);
    w.neighbors.history.emplace_back(r.h[0], r.h[1], r.h[2]);
  }
  return w;
}

}  // namespace mgcd::dist
