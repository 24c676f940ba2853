#include "mgcd/dem/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cut_choice.hpp"
#include "forces.hpp"
#include "piece_forces.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/measures.hpp"
#include "mgcd/dem/stability.hpp"
#include "owned_tally.hpp"
#include "reorder.hpp"

namespace mgcd::dem {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point& t) {
  const Clock::time_point now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

std::string check_state(const SimulationState& s, double skin) {
  const ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  const bool sizes = p.velocity.size() == n && p.omega.size() == n && p.force.size() == n &&
                     p.torque.size() == n && p.radius.size() == n && p.inv_mass.size() == n &&
                     p.inv_inertia.size() == n && p.target_radius.size() == n &&
                     p.mass.size() == n && p.inertia.size() == n && p.id.size() == n &&
                     p.species.size() == n && s.wall_history.size() == n &&
                     s.neighbors.history.size() == s.neighbors.pairs.size() &&
                     s.neighbors.ref_position.size() == n && s.neighbors.ref_radius.size() == n;
  if (!sizes) return "SimulationState: array sizes disagree (not a state this engine wrote)";
  for (const Pair& pr : s.neighbors.pairs)
    if (!(pr.i < pr.j && pr.j < n))
      return "SimulationState: pair list names a particle out of range";
  double r_max = 0.0;
  for (double r : p.target_radius) r_max = std::max(r_max, r);
  if (!(std::min(s.box.lx, s.box.ly) > 4.0 * (r_max + 0.5 * skin)))
    return "SimulationState: box sides must exceed 4 (R_max + skin/2) (minimum-image pairs)";
  return {};
}

std::string overlap_message(std::uint64_t step, std::uint64_t slot, std::uint64_t id, double ratio,
                            double limit) {
  std::ostringstream s;
  s.precision(6);
  s << "overlap runaway at step " << step << ": particle slot " << slot << " (id " << id
    << ") overlaps by " << ratio << " of the smaller target radius (max_overlap_ratio = " << limit
    << "); reduce dt or check the initial state";
  return s.str();
}

std::string speed_message(std::uint64_t step, std::uint64_t slot, std::uint64_t id, double speed,
                          double spin_speed, double limit) {
  std::ostringstream s;
  s.precision(6);
  s << "speed runaway at step " << step << ": particle slot " << slot << " (id " << id
    << ") has |v| = " << speed << " m/s, |w| R = " << spin_speed << " m/s (max_speed = " << limit
    << ", or not a number); reduce dt or check the initial state";
  return s.str();
}

}  // namespace

std::string_view run_end_name(RunEnd e) noexcept {
  switch (e) {
    case RunEnd::kNone:
      return "running";
    case RunEnd::kStepLimit:
      return "step limit";
    case RunEnd::kSettled:
      return "settled";
    case RunEnd::kError:
      return "error";
  }
  return "?";
}

Simulation::Simulation(const DemParams& params, const InitialState& initial,
                       const SimulationOptions& options)
    : params_(params),
      options_(options),
      neighbors_(options.detector, options.binning),
      pair_forces_(std::make_unique<detail::PairForces>()),
      wall_(std::make_unique<detail::WallContacts>()),
      reorder_(std::make_unique<detail::ReorderScratch>()),
      pieces_(std::make_unique<detail::PieceScratch>()),
      cut_(std::make_unique<detail::CutChooser>()),
      ghost_pairs_(std::make_unique<detail::GhostPairs>()) {
  if (std::string e = validate(params); !e.empty()) throw std::invalid_argument(e);
  if (std::string e = validate(initial, params.skin); !e.empty()) throw std::invalid_argument(e);
  neighbors_.set_j_incidence(options_.force_stage == ForceStage::kGather);
  law_ = ContactLaw::from(params_);
  state_.box = initial.box;
  ParticleStore& p = state_.particles;
  const std::size_t n = initial.position.size();
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.position[i] = initial.position[i];
    if (!initial.velocity.empty()) p.velocity[i] = initial.velocity[i];
    if (!initial.omega.empty()) p.omega[i] = initial.omega[i];
    p.target_radius[i] = initial.radius[i];
    p.radius[i] = params_.growing_steps > 0 ? 0.0 : initial.radius[i];
    p.species[i] = initial.species.empty() ? 0u : initial.species[i];
    p.id[i] = initial.id.empty() ? static_cast<std::uint64_t>(i) : initial.id[i];
  }
  p.set_mass_properties(params_.density);
  state_.wall_history.assign(n, Vec3d::Zero());
  warnings_ = time_step_warnings(p, params_);
  // Prime the integrator: the first half kick needs the forces at t = 0. The first build's
  // renumbering had no list to weigh the work by (morton_split.hpp): once there is one, the
  // particles are renumbered by it and the list is built again.
  if (std::string e = build_list(); !e.empty()) throw std::invalid_argument(e);
  if (options_.reorder_every > 0)
    if (std::string e = build_list(/*renumber_now=*/true); !e.empty())
      throw std::invalid_argument(e);
  wall_->prepare(state_.wall_history);
  (void)evaluate_forces(/*growing=*/params_.growing_steps > 0, /*kick=*/false);
}

Simulation::Simulation(const DemParams& params, SimulationState state,
                       const SimulationOptions& options)
    : params_(params),
      options_(options),
      state_(std::move(state)),
      neighbors_(options.detector, options.binning),
      pair_forces_(std::make_unique<detail::PairForces>()),
      wall_(std::make_unique<detail::WallContacts>()),
      reorder_(std::make_unique<detail::ReorderScratch>()),
      pieces_(std::make_unique<detail::PieceScratch>()),
      cut_(std::make_unique<detail::CutChooser>()),
      ghost_pairs_(std::make_unique<detail::GhostPairs>()) {
  if (std::string e = validate(params); !e.empty()) throw std::invalid_argument(e);
  if (std::string e = check_state(state_, params.skin); !e.empty()) throw std::invalid_argument(e);
  neighbors_.set_j_incidence(options_.force_stage == ForceStage::kGather);
  law_ = ContactLaw::from(params_);
  warnings_ = time_step_warnings(state_.particles, params_);
  neighbors_.restore(state_.neighbors, state_.particles.size(), state_.box, params_.skin);
  prepare_derived();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

Stage Simulation::stage() const noexcept {
  return state_.step < params_.growing_steps ? Stage::kGrowing : Stage::kSettling;
}

std::string Simulation::build_list(bool renumber_now) {
  const std::uint32_t every = options_.reorder_every;
  const bool renumber = renumber_now || (every > 0 && state_.neighbors.builds % every == 0);
  if (partition_ != nullptr) {
    // Migration, renumbering and ghosts are the partition's; slots always move.
    std::string e =
        partition_->rebuild(state_, neighbors_, params_.skin, options_.margins, renumber);
    if (!e.empty()) return e;
    detail::prepare_pairs(law_, params_.mu_pp, state_.particles, state_.neighbors,
                          options_.force_stage == ForceStage::kGather, *pair_forces_);
    pieces_->valid = false;
    wall_->prepare(state_.wall_history);
    return {};
  }
  if (renumber) {
    par::ProfileLabel label("detect: renumber");
    detail::reorder_particles(state_.particles, state_.neighbors, state_.wall_history, state_.box,
                              *reorder_, neighbors_.spare_pair_buffers());
  }
  std::string e = neighbors_.rebuild(state_.particles, state_.box, params_.skin, state_.neighbors,
                                     options_.margins);
  if (!e.empty()) return e;
  par::ProfileLabel label("detect: pair data");
  detail::prepare_pairs(law_, params_.mu_pp, state_.particles, state_.neighbors,
                        options_.force_stage == ForceStage::kGather, *pair_forces_);
  pieces_->valid = false;
  // The wall's per-particle data is indexed by slot: it only needs redoing when slots moved.
  if (renumber) wall_->prepare(state_.wall_history);
  return {};
}

void Simulation::prepare_derived() {
  detail::prepare_pairs(law_, params_.mu_pp, state_.particles, state_.neighbors,
                        options_.force_stage == ForceStage::kGather, *pair_forces_);
  pieces_->valid = false;
  wall_->prepare(state_.wall_history);
}

namespace {

// Particles per thread below which a step is too small to split: one piece on the calling
// thread then (fork and join would cost more than the work).
constexpr std::size_t kMinParticlesPerPiece = 1000;
// The cut is redone from the pieces' measured times when, over this many steps, the slowest
// piece took more than this much of the mean.
constexpr std::uint64_t kRebalanceSteps = 64;
constexpr double kRebalanceTolerance = 1.04;

std::size_t auto_pieces(std::size_t n) {
  const std::size_t threads = static_cast<std::size_t>(std::max(1, par::max_threads()));
  return std::max<std::size_t>(1, std::min(threads, n / kMinParticlesPerPiece));
}

}  // namespace

void Simulation::prepare_pieces() {
  detail::PieceScratch& ps = *pieces_;
  const std::size_t n = state_.particles.size();
  // Automatic: as many pieces as threads, unless the step is too small to split, or the last
  // probe found one piece faster on this machine (cut_choice.hpp).
  const std::size_t want = options_.pieces > 0 ? options_.pieces : cut_->pieces(auto_pieces(n));
  const std::vector<std::uint32_t>& i_start = neighbors_.incidence().i_start;
  if (ps.valid && ps.pieces == want) {
    // Every so many steps the cut follows the measured times of its pieces.
    if (!detail::rebalance(ps, kRebalanceSteps, kRebalanceTolerance)) return;
  } else {
    if (ps.layout.leaf.empty() || ps.layout.n != n) {
      detail::make_leaves(n, ps.layout);
      ps.leaf_scale.clear();
    }
    if (want > 1)
      detail::count_touching(
          detail::PairInputs::of(state_.particles, state_.box, state_.neighbors, *pair_forces_),
          ps.layout, i_start, ps.leaf_touching);
    else
      ps.leaf_touching.clear();
    // The estimate from the new list, times what the clock taught the earlier cuts.
    detail::leaf_costs(i_start, ps.leaf_touching, ps.layout, ps.leaf_cost);
    ps.leaf_scale.resize(ps.leaf_cost.size(), 1.0);
    for (std::size_t l = 0; l < ps.leaf_cost.size(); ++l) ps.leaf_cost[l] *= ps.leaf_scale[l];
    ps.piece_seconds.clear();
    ps.timed_steps = 0;
  }
  detail::build_pieces(want, state_.neighbors.pairs, i_start, ps.leaf_cost, ps.layout);
  ps.halo.build(ps.layout, state_.neighbors.pairs, state_.neighbors.history,
                pair_forces_->touched, pair_forces_->eta);
  ps.pieces = want;
  ps.valid = true;
}

std::size_t Simulation::force_pieces() const noexcept { return pieces_->layout.pieces(); }

detail::KickTally Simulation::evaluate_forces(bool growing, bool kick) {
  // While growing: radii ramp at dR/dt = R_target / (growing_steps dt), gravity is off.
  const double grow_rate =
      growing ? 1.0 / (static_cast<double>(params_.growing_steps) * params_.dt) : 0.0;
  // Fewer than a quarter of the listed pairs touched in the last step: the sparse touching test
  // (bitwise the same result, only faster there).
  const bool sparse = 4 * last_.contacts < state_.neighbors.pairs.size();
  const detail::FinishArgs fa{law_,
                              params_.mu_wall,
                              grow_rate,
                              growing ? 0.0 : params_.gravity,
                              kick,
                              params_.dt,
                              params_.max_speed,
                              state_.particles,
                              state_.wall_history,
                              *wall_,
                              partition_ != nullptr ? partition_->owned().data() : nullptr,
                              partition_ != nullptr ? partition_->global_slot().data() : nullptr};
  Clock::time_point t = Clock::now();
  detail::ContactTally pairs;
  detail::GatherTally g;
  if (options_.force_stage == ForceStage::kGather) {
    pairs = detail::compute_pair_forces(law_, params_.mu_pp, grow_rate, state_.particles,
                                        state_.box, state_.neighbors, sparse, *pair_forces_);
    seconds_.forces += seconds_since(t);
    par::ProfileLabel label("gather");
    g = detail::gather_and_kick(fa, neighbors_.incidence(), *pair_forces_);
    seconds_.gather += seconds_since(t);
  } else {
    prepare_pieces();
    const detail::StepTally st = detail::piece_forces(
        fa, params_.mu_pp, state_.box, state_.neighbors, sparse, *pieces_, *pair_forces_);
    // One fused pass: its wall time is split in the proportion of its thread seconds.
    const double wall = seconds_since(t), rest = std::max(0.0, wall - st.halo_seconds);
    const double busy = st.pair_seconds + st.finish_seconds;
    const double pair_share = busy > 0.0 ? st.pair_seconds / busy : 0.5;
    seconds_.forces += st.halo_seconds + rest * pair_share;
    seconds_.gather += rest * (1.0 - pair_share);
    pairs = st.pairs;
    g = st.finish;
  }
  pair_forces_valid_ = true;
  owned_figures_ = g.owned;
  const detail::ContactTally all = detail::ContactTally::join(pairs, g.wall);
  last_.contacts = pairs.contacts;
  last_.wall_contacts = g.wall.contacts;
  last_.listed_pairs = state_.neighbors.pairs.size();
  last_.max_overlap = all.max_overlap;
  last_.max_overlap_ratio = all.max_overlap_ratio;
  worst_ = all.worst;
  // (With a partition the guard runs on every rank's figures: partitioned_figures.)
  if (partition_ == nullptr && all.max_overlap_ratio > params_.max_overlap_ratio) {
    const std::uint32_t k = all.worst;
    status_ = RunStatus{RunEnd::kError,
                        overlap_message(state_.step, k, state_.particles.id[k],
                                        all.max_overlap_ratio, params_.max_overlap_ratio)};
  }
  return g.kick;
}

RunStatus Simulation::step() {
  if (status_.finished()) return status_;
  if (state_.step >= params_.total_steps) {
    status_ = RunStatus{RunEnd::kStepLimit, "reached total_steps"};
    return status_;
  }
  const std::uint64_t k = state_.step;
  const std::uint64_t grow = params_.growing_steps;
  ParticleStore& p = state_.particles;

  Clock::time_point t = Clock::now();
  std::optional<par::ProfileLabel> label(std::in_place, "integrate");
  const double grow_fraction =
      k < grow ? static_cast<double>(k + 1) / static_cast<double>(grow) : -1.0;
  // On the forces stage's pieces when there are several (the same particles on the same thread
  // as in the last forces stage), else in fixed parallel pieces; the same result either way.
  const detail::PieceLayout& layout = pieces_->layout;
  const bool on_pieces =
      options_.force_stage == ForceStage::kPieces && layout.n == p.size() && layout.pieces() > 0;
  // With a partition, the distances of the rank's own particles only.
  const std::uint8_t* owned = partition_ != nullptr ? partition_->owned().data() : nullptr;
  // Each piece also writes its part of the cut's halo for the forces stage; not with a
  // partition, whose ghosts get their owners' data after the drift (the forces stage writes it).
  detail::CutHalo* halo = partition_ == nullptr && layout.pieces() > 1 ? &pieces_->halo : nullptr;
  const detail::TopTwo moved =
      on_pieces ? detail::kick_drift(p, params_.dt, grow_fraction, state_.neighbors, layout.first,
                                     owned, halo)
                : detail::kick_drift(p, params_.dt, grow_fraction, state_.neighbors, owned);
  last_.rebuilt = detail::list_expired(moved, params_.skin, options_.rebuild_test);
  if (partition_ != nullptr) {
    // The ghosts drifted on partial forces: their owners' data replaces it, and the rebuild
    // test is every rank's.
    partition_->refresh_ghosts(p, /*radii=*/grow_fraction >= 0.0);
    const std::array<double, 2> d = partition_->top_two({moved.first, moved.second});
    last_.rebuilt =
        detail::list_expired(detail::TopTwo{d[0], d[1]}, params_.skin, options_.rebuild_test);
  }
  const double integrate_seconds = seconds_since(t);
  seconds_.integrate += integrate_seconds;

  label.emplace("detect");
  if (last_.rebuilt) {
    if (std::string e = build_list(); !e.empty()) {
      status_ = RunStatus{RunEnd::kError, "step " + std::to_string(k) + ": " + e};
      return status_;
    }
  }
  seconds_.detect += seconds_since(t);

  label.emplace("forces");
  const detail::KickTally kt = evaluate_forces(/*growing=*/k < grow, /*kick=*/true);
  label.reset();
  if (options_.pieces == 0 && options_.force_stage == ForceStage::kPieces)
    cut_->record(pieces_->layout.pieces(), integrate_seconds + seconds_since(t), last_.rebuilt);
  ++seconds_.steps;
  if (options_.force_stage == ForceStage::kPieces && pieces_->layout.pieces() > 1)
    ++seconds_.split_steps;
  ++state_.step;

  last_.kinetic_translational = kt.translational_energy();
  last_.kinetic_rotational = kt.rotational_energy();
  last_.max_speed = std::sqrt(kt.max_speed2);
  if (partition_ != nullptr) {
    partitioned_figures();
    seconds_.gather += seconds_since(t);
  } else if (kt.first_bad < p.size()) {
    const std::size_t b = kt.first_bad;
    status_ = RunStatus{RunEnd::kError,
                        speed_message(k, b, p.id[b], p.velocity[b].norm(),
                                      p.omega[b].norm() * p.target_radius[b], params_.max_speed)};
  }
  if (status_.finished()) return status_;

  const std::uint64_t n_all = partition_ != nullptr ? particles_all_ : p.size();
  if (k >= grow && params_.settled_ke_per_particle > 0.0 && n_all > 0 &&
      state_.step - grow >= params_.settle_min_steps) {
    const double ke =
        (last_.kinetic_translational + last_.kinetic_rotational) / static_cast<double>(n_all);
    if (ke < params_.settled_ke_per_particle) {
      std::ostringstream s;
      s.precision(6);
      s << "settled at step " << state_.step << ": kinetic energy per particle " << ke
        << " J < settled_ke_per_particle = " << params_.settled_ke_per_particle << " J";
      status_ = RunStatus{RunEnd::kSettled, s.str()};
      return status_;
    }
  }
  if (state_.step >= params_.total_steps)
    status_ = RunStatus{RunEnd::kStepLimit,
                        "reached total_steps = " + std::to_string(params_.total_steps)};
  return status_;
}

void Simulation::end_settled(std::string message) {
  if (!status_.finished()) status_ = RunStatus{RunEnd::kSettled, std::move(message)};
}

void Simulation::partitioned_figures() {
  const ParticleStore& p = state_.particles;
  // The forces stage's overlaps are exact maxima over real pairs (ghosts' too: their positions
  // and radii are their owners'), so the ranks' maxima are the one-process maximum.
  if (!ghost_pairs_->belong_to(state_.neighbors))
    *ghost_pairs_ = detail::ghost_pairs(state_.neighbors, partition_->owned());
  // (last_.contacts: the forces stage's count over every listed pair, ghosts' included.)
  // (The owned particles' figures came from the finish's closing kick: owned_figures_.)
  RankTally mine = RankTally::join(
      detail::owned_pair_tally(*ghost_pairs_, pair_forces_->touched, last_.contacts),
      owned_figures_);
  if (last_.max_overlap_ratio > 0.0 || last_.max_overlap > 0.0) {
    mine.max_overlap = last_.max_overlap;
    mine.max_overlap_ratio = last_.max_overlap_ratio;
    mine.worst_slot = partition_->global_slot()[worst_];
    mine.worst_id = p.id[worst_];
  }
  const RankTally t = partition_->reduce(mine);
  particles_all_ = t.particles;
  last_.contacts = t.contacts;
  last_.wall_contacts = t.wall_contacts;
  last_.listed_pairs = t.listed_pairs;
  last_.max_overlap = t.max_overlap;
  last_.max_overlap_ratio = t.max_overlap_ratio;
  last_.kinetic_translational = t.translational_energy();
  last_.kinetic_rotational = t.rotational_energy();
  last_.max_speed = std::sqrt(t.max_speed2);
  const std::uint64_t k = state_.step - 1;
  // The one-process messages, particles named by global slot (the same on every rank).
  if (t.max_overlap_ratio > params_.max_overlap_ratio)
    status_ =
        RunStatus{RunEnd::kError, overlap_message(k, t.worst_slot, t.worst_id, t.max_overlap_ratio,
                                                  params_.max_overlap_ratio)};
  if (t.bad_slot != ~std::uint64_t{0})
    status_ = RunStatus{RunEnd::kError, speed_message(k, t.bad_slot, t.bad_id, t.bad_speed,
                                                      t.bad_spin_speed, params_.max_speed)};
}

RunStatus Simulation::run(std::uint64_t n) {
  for (std::uint64_t s = 0; s < n && !status_.finished(); ++s) (void)step();
  return status_;
}

RunStatus Simulation::run_to_end() {
  while (!status_.finished()) (void)step();
  return status_;
}

std::string Simulation::rebuild_neighbors() {
  Clock::time_point t = Clock::now();
  std::string e = build_list();
  if (e.empty()) pair_forces_valid_ = false;
  seconds_.detect += seconds_since(t);
  return e;
}

std::vector<ContactRecord> Simulation::contacts() const {
  std::vector<ContactRecord> out;
  const ParticleStore& p = state_.particles;
  const NeighborState& nb = state_.neighbors;
  // After rebuild_neighbors() the per-pair forces of the last step are indexed by the old
  // list: recompute the normal force then (a pure function, on a copy of the history).
  const bool have_forces = pair_forces_valid_;
  const detail::PairForces& pf = *pair_forces_;
  for (std::size_t q = 0; q < nb.pairs.size(); ++q) {
    const Pair& pr = nb.pairs[q];
    const Vec3d d = branch(p, state_.box, pr);
    const double sum = p.radius[pr.i] + p.radius[pr.j];
    const double d2 = d.squaredNorm();
    if (!(d2 < sum * sum)) continue;
    const double dist = std::sqrt(d2);
    ContactRecord c;
    c.i = pr.i;
    c.j = pr.j;
    c.shift = pr.shift;
    c.overlap = sum - dist;
    if (have_forces && pf.has_force(q)) {
      c.normal_force = pf.normal_force[q];
    } else {
      Vec3d h = nb.history[q];
      ContactForce cf;
      (void)pair_contact(law_, d, p.radius[pr.i], p.radius[pr.j], p.velocity[pr.i],
                         p.velocity[pr.j], p.omega[pr.i], p.omega[pr.j],
                         dashpot_eta(law_, p.inv_mass[pr.i] + p.inv_mass[pr.j]), params_.mu_pp, 0.0,
                         h, cf);
      c.normal_force = cf.normal_force;
    }
    out.push_back(c);
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.position[i].z() < p.radius[i])) continue;
    ContactRecord c;
    c.i = static_cast<std::uint32_t>(i);
    c.j = ContactRecord::kWall;
    c.overlap = p.radius[i] - p.position[i].z();
    if (have_forces) {
      c.normal_force = wall_->normal_force[i];
    } else {
      Vec3d h = state_.wall_history[i];
      ContactForce cf;
      (void)wall_contact(law_, p.position[i].z(), p.radius[i], p.velocity[i], p.omega[i],
                         dashpot_eta(law_, p.inv_mass[i]), params_.mu_wall, 0.0, h, cf);
      c.normal_force = cf.normal_force;
    }
    out.push_back(c);
  }
  return out;
}

double Simulation::elastic_energy() const {
  const ParticleStore& p = state_.particles;
  const NeighborState& nb = state_.neighbors;
  const double kn = 0.5 * law_.k_n, ks = 0.5 * law_.k_s;
  const auto plus = [](double a, double b) { return a + b; };
  const double pairs = par::reduce(
      std::size_t{0}, nb.pairs.size(), 4096, 0.0,
      [&](std::size_t b, std::size_t e, double acc) {
        for (std::size_t q = b; q < e; ++q) {
          const Pair& pr = nb.pairs[q];
          const double sum = p.radius[pr.i] + p.radius[pr.j];
          const double d2 = branch(p, state_.box, pr).squaredNorm();
          if (!(d2 < sum * sum)) continue;
          const double xi = sum - std::sqrt(d2);
          acc += kn * xi * xi + ks * nb.history[q].squaredNorm();
        }
        return acc;
      },
      plus);
  const double wall = par::reduce(
      std::size_t{0}, p.size(), 4096, 0.0,
      [&](std::size_t b, std::size_t e, double acc) {
        for (std::size_t k = b; k < e; ++k) {
          const double xi = p.radius[k] - p.position[k].z();
          if (xi > 0.0) acc += kn * xi * xi + ks * state_.wall_history[k].squaredNorm();
        }
        return acc;
      },
      plus);
  return pairs + wall;
}

std::vector<std::uint32_t> Simulation::coordination() const {
  return coordination_numbers(state_.particles, state_.box, state_.neighbors.pairs, true);
}

}  // namespace mgcd::dem
