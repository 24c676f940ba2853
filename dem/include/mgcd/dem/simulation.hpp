#pragma once
/// A DEM run: the paper's packing protocol (growing stage, then settling under gravity) on the
/// particles of an InitialState, stepped through a fixed pipeline of named stages.
///
/// One step (velocity Verlet; docs/architecture.md "One DEM step"):
///   integrate  first half kick v += dt/2 F/m, w += dt/2 T/I, drift x += dt v; radius ramp;
///              the neighbour list's validity test on the fly
///   detect     if two particles' displacements (+ growth) since the build sum to more than
///              the skin (SimulationOptions::rebuild_test): wrap x, y into the box,
///              rebuild the neighbour list with the multigrid detector, carry the histories
///   forces     per listed pair, in parallel: normal, damping, tangential spring (history)
///   gather     per particle, in CSR incidence order: pair forces and torques, the bottom wall
///              (own history), gravity (off while growing); then that particle's closing half
///              kick, energies and the speed guard (fused: one pass over the particles)
/// Every stage is parallel through mgcd::par with fixed pieces, so the state after any number
/// of steps is bitwise the same for any thread count.
///
/// Errors are values: a run that blows up (a NaN, a particle faster than max_speed, an overlap
/// beyond max_overlap_ratio) stops with RunEnd::kError and a message naming the step and the
/// particle; every later step() returns the same status. Construction throws
/// std::invalid_argument on bad parameters or a bad initial state (the message names the field).
///
/// Threading contract: one caller at a time; the thread count is whatever the caller's
/// mgcd::par::ThreadLimit allows.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mgcd/core/detector.hpp"
#include "mgcd/core/multigrid.hpp"
#include "mgcd/dem/contact_model.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/params.hpp"
#include "mgcd/dem/particle_store.hpp"
#include "mgcd/dem/partition.hpp"

namespace mgcd::dem {

namespace detail {
struct PairForces;
struct WallContacts;
struct KickTally;
struct ReorderScratch;
struct PieceScratch;
class CutChooser;
struct GhostPairs;
}  // namespace detail

enum class Stage : std::uint8_t {
  kGrowing,   ///< Radii ramp 0 -> target, gravity off.
  kSettling,  ///< Target radii, gravity on.
};

/// Why a run ended (kNone: it has not).
enum class RunEnd : std::uint8_t { kNone, kStepLimit, kSettled, kError };
[[nodiscard]] std::string_view run_end_name(RunEnd e) noexcept;

struct [[nodiscard]] RunStatus {
  RunEnd end = RunEnd::kNone;
  std::string message;  ///< kError: what, at which step, which particle. Otherwise a summary.
  [[nodiscard]] bool ok() const noexcept { return end != RunEnd::kError; }
  [[nodiscard]] bool finished() const noexcept { return end != RunEnd::kNone; }
};

/// What the last step saw (cheap: gathered by the stages' own reductions).
struct StepStats {
  std::uint64_t contacts = 0;          ///< Touching particle pairs.
  std::uint64_t wall_contacts = 0;     ///< Particles touching the bottom wall.
  std::uint64_t listed_pairs = 0;      ///< Pairs in the neighbour list.
  double max_overlap = 0.0;            ///< (m), pairs and wall.
  double max_overlap_ratio = 0.0;      ///< Overlap / smaller target radius.
  double kinetic_translational = 0.0;  ///< (J)
  double kinetic_rotational = 0.0;     ///< (J)
  double max_speed = 0.0;              ///< (m/s)
  bool rebuilt = false;                ///< The neighbour list was rebuilt in this step.
};

/// Wall seconds per stage, summed over the steps since the last reset.
struct StageSeconds {
  double detect = 0.0;     ///< Rebuild check, wrap, multigrid detection, merge, incidence.
  double forces = 0.0;     ///< Pair forces.
  double gather = 0.0;     ///< Per-particle sums, wall, gravity, closing half kick.
  double integrate = 0.0;  ///< First half kick and drift (the closing kick is in gather).
  std::uint64_t steps = 0;
  std::uint64_t split_steps = 0;  ///< Steps whose forces stage ran on more than one piece.
  [[nodiscard]] double total() const noexcept { return detect + forces + gather + integrate; }
};

/// Everything a resumed run needs to continue bitwise as if never stopped: plain vectors and
/// numbers, no pointers (io serializes it). Derived data (the CSR incidence, per-pair force
/// scratch, the detector's buffers) is rebuilt from it.
struct SimulationState {
  std::uint64_t step = 0;  ///< Steps done.
  PackingBox box;
  ParticleStore particles;  ///< force/torque: of the last evaluation (the next kick needs them).
  NeighborState neighbors;
  std::vector<Vec3d> wall_history;  ///< Tangential spring with the wall, per particle (m).
};

/// The forces stage's way of making each particle's sum of pair forces.
enum class ForceStage : std::uint8_t {
  /// Owned pieces (production): each thread scatters its piece's pairs straight into its own
  /// particles' sums; only the pairs that cross into a later piece are stored and read back.
  kPieces,
  /// Every listed pair's force stored, then summed per particle through the CSR incidence (the
  /// reference twin of kPieces, for tests; more memory traffic per pair).
  kGather,
};

struct SimulationOptions {
  DetectorOptions detector;  ///< Level plan and cell storage of the multigrid.
  /// How the multigrid finds cross-level pairs. Every choice reports the same sorted pairs, so
  /// the run is bitwise the same; single insert bins each sphere once (measured faster on the
  /// binary bed, README "DEM against LIGGGHTS and LAMMPS").
  MultigridBinning binning = MultigridBinning::kSingleInsert;
  /// Renumber the particles along a Morton curve before every this-many-th neighbour build
  /// (the first build included); 0: never. Keeps neighbours close in memory as particles move;
  /// slots change, ids do not (output and restart go by id). Part of the run's definition:
  /// a resumed run must use the same value to continue bitwise.
  std::uint32_t reorder_every = 10;
  /// When the neighbour list is rebuilt (neighbor_list.hpp). Part of the run's definition too:
  /// a resumed run must use the same test to continue bitwise.
  RebuildTest rebuild_test = RebuildTest::kTwoLargest;
  /// Per-particle list margins for fast particles (neighbor_list.hpp). They change which pairs
  /// are listed, not which touch: a run is the same physics with any margins, though not
  /// bitwise (the renumbering and the sums follow the list). Part of the run's definition.
  SpeedMargins margins;
  /// How the forces stage sums each particle's pair forces; both give the same state bitwise
  /// (each particle adds its pairs in increasing partner order).
  ForceStage force_stage = ForceStage::kPieces;
  /// Pieces of the forces stage (kPieces): 0 picks them from the thread count and the size of
  /// the step (one piece on the calling thread when the step is too small to split, or when a
  /// probe every few thousand steps measures one piece faster than one per thread on this
  /// machine); any other value forces that many. The cut never changes the state (tests check
  /// it does not).
  std::uint32_t pieces = 0;
};

/// One touching contact, for output (contact network).
struct ContactRecord {
  static constexpr std::uint32_t kWall = 0xFFFFFFFFu;
  std::uint32_t i = 0;
  std::uint32_t j = 0;                 ///< kWall: contact with the bottom wall.
  std::array<std::int8_t, 3> shift{};  ///< Periodic image of j (as in mgcd::Pair).
  double overlap = 0.0;                ///< (m)
  double normal_force = 0.0;           ///< Signed, > 0 repulsive (N), as applied last step.
};

class Simulation {
 public:
  /// Starts a run. While growing_steps > 0 the radii start at 0 (the growing protocol);
  /// otherwise at their targets, with gravity on (e.g. a peer's state).
  Simulation(const DemParams& params, const InitialState& initial,
             const SimulationOptions& options = {});
  /// Resumes a run from its state (a checkpoint).
  Simulation(const DemParams& params, SimulationState state, const SimulationOptions& options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// One step. Returns the run's status after it (kNone while the run goes on).
  RunStatus step();
  /// Up to n steps; stops early when the run ends.
  RunStatus run(std::uint64_t n);
  /// Steps until total_steps, the settled criterion, or an error.
  RunStatus run_to_end();
  /// Ends the run as settled by a criterion its caller judges (mgcd-pack's creep rule): status()
  /// becomes RunEnd::kSettled with `message`. Does nothing once the run has ended.
  void end_settled(std::string message);
  /// Rebuilds the neighbour list now (histories carried), e.g. to test or before a checkpoint.
  /// Counts as a build for SimulationOptions::reorder_every.
  [[nodiscard]] std::string rebuild_neighbors();

  [[nodiscard]] const DemParams& params() const noexcept { return params_; }
  [[nodiscard]] const ContactLaw& law() const noexcept { return law_; }
  [[nodiscard]] const SimulationState& state() const noexcept { return state_; }
  [[nodiscard]] const ParticleStore& particles() const noexcept { return state_.particles; }
  [[nodiscard]] const PackingBox& box() const noexcept { return state_.box; }
  [[nodiscard]] std::uint64_t step_count() const noexcept { return state_.step; }
  [[nodiscard]] double time() const noexcept {
    return static_cast<double>(state_.step) * params_.dt;
  }
  [[nodiscard]] Stage stage() const noexcept;
  [[nodiscard]] const RunStatus& status() const noexcept { return status_; }
  [[nodiscard]] const StepStats& last_step() const noexcept { return last_; }
  [[nodiscard]] const StageSeconds& seconds() const noexcept { return seconds_; }
  void reset_seconds() noexcept { seconds_ = StageSeconds{}; }
  /// Warnings found at construction (time step); one line each. The app logs them.
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return warnings_; }
  /// Neighbour-list builds so far, and the last detector call's statistics.
  [[nodiscard]] std::uint64_t rebuilds() const noexcept { return state_.neighbors.builds; }
  [[nodiscard]] const DetectStats& detect_stats() const noexcept {
    return neighbors_.detect_stats();
  }
  /// The multigrid level of each particle (slot order) at the last neighbour build, also right
  /// after a resume: an index into detect_stats().levels, 0 = coarsest.
  void native_levels(std::vector<std::uint8_t>& out) const { neighbors_.native_levels(out); }

  /// Touching contacts (pairs and wall) with the normal force applied in the last step
  /// (recomputed from the current state when there is none: after rebuild_neighbors() or
  /// before the first step of a resumed run).
  [[nodiscard]] std::vector<ContactRecord> contacts() const;
  /// Contacts per particle (pairs, plus 1 when touching the wall).
  [[nodiscard]] std::vector<std::uint32_t> coordination() const;
  /// Spring energy 1/2 k_n xi_n^2 + 1/2 k_s |xi_s|^2 of all contacts, pairs and wall (J), from
  /// the current state: with kinetic and gravitational energy, the total that an elastic
  /// frictionless run conserves. A pass over the pairs (the same value for any thread count).
  [[nodiscard]] double elastic_energy() const;
  /// Pieces the forces stage ran on in the last step (1: on the calling thread).
  [[nodiscard]] std::size_t force_pieces() const noexcept;
  /// Sets SimulationOptions::pieces from the next step on (the state does not depend on it).
  void set_pieces(std::uint32_t pieces) noexcept { options_.pieces = pieces; }
  /// Runs this Simulation as one rank's part of a distributed run (partition.hpp), from the
  /// next step on; nullptr: alone. The partition must outlive the Simulation or be unset. The
  /// state must then be the rank's local state (owned and ghost particles in global slot
  /// order), and last_step() reports the figures of all ranks.
  void set_partition(Partition* partition) noexcept { partition_ = partition; }

 private:
  /// Per-pair and per-particle derived data of the current list (after a resume).
  void prepare_derived();
  /// Renumbers (every reorder_every-th build, or now), rebuilds the list, and redoes the
  /// derived data the build invalidated.
  [[nodiscard]] std::string build_list(bool renumber_now = false);
  detail::KickTally evaluate_forces(bool growing, bool kick);
  /// With a partition: the step's figures of all ranks into last_, and the guards on them.
  void partitioned_figures();
  /// The forces stage's pieces for this step: rebuilt after a neighbour build or when the
  /// thread count changed.
  void prepare_pieces();

  DemParams params_;
  SimulationOptions options_;
  ContactLaw law_;
  SimulationState state_;
  NeighborList neighbors_;
  std::unique_ptr<detail::PairForces> pair_forces_;
  std::unique_ptr<detail::WallContacts> wall_;
  std::unique_ptr<detail::ReorderScratch> reorder_;
  std::unique_ptr<detail::PieceScratch> pieces_;
  std::unique_ptr<detail::CutChooser> cut_;  ///< One piece or all threads' (automatic pieces).
  std::unique_ptr<detail::GhostPairs> ghost_pairs_;  ///< With a partition: this list's.
  RankTally owned_figures_;  ///< With a partition: the last closing kick's owned figures.
  bool pair_forces_valid_ = false;                   ///< pair_forces_ belong to the current list.
  StepStats last_;
  StageSeconds seconds_;
  RunStatus status_;
  std::vector<std::string> warnings_;
  Partition* partition_ = nullptr;
  std::uint64_t particles_all_ = 0;  ///< With a partition: every rank's owned particles.
  std::uint32_t worst_ = 0;          ///< Slot of the last forces stage's largest overlap ratio.
};

/// FNV-1a over the bytes of positions, velocities, angular velocities, radii, forces and torques:
/// equal hashes mean bitwise-equal particle states (the determinism tests; mgcd_dem_throughput and
/// mgcd-pack --tune-threads print the state's).
[[nodiscard]] std::uint64_t state_hash(const ParticleStore& p) noexcept;
/// As state_hash, plus the pair list, the tangential histories and the wall histories.
[[nodiscard]] std::uint64_t state_hash(const SimulationState& s) noexcept;

}  // namespace mgcd::dem
