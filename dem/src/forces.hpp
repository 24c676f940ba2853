#pragma once
// The force stages of one step (internal).
//
// The production path (piece_forces.hpp) runs over owned pieces (pieces.hpp): per piece its
// incoming cross pairs, its interior pairs, its outgoing cross pairs, each force added straight
// into its particles' sums (scatter; the cross pairs from the cut's halo, halo.hpp), and the
// per-particle finish (wall, gravity, closing half kick). The reference path, its twin for the
// tests, computes every pair stored per pair (compute_pair_forces) and sums each particle's
// pairs through the CSR incidence (gather_and_kick). Both add each particle's pair forces in
// increasing partner order, so they are bitwise the same, for any thread count and any cut.

#include <cstdint>
#include <vector>

#include "integrator.hpp"
#include "mgcd/dem/contact_model.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"
#include "mgcd/dem/partition.hpp"
#include "pieces.hpp"

namespace mgcd::dem::detail {


/// Per-pair results of the forces stage, indexed like NeighborState::pairs.
struct PairForces {
  /// Signed normal force (N, > 0 repulsive) of each listed pair that touched at the last forces
  /// stage (the contact output reads it); stale for the pairs apart.
  std::vector<double> normal_force;
  /// The reference path only (ForceStage::kGather; empty otherwise): per listed pair the force
  /// on i (N) and n x F_t (N), zero for the pairs apart after a dense pass.
  std::vector<Vec3d> force;
  std::vector<Vec3d> n_cross_ft;
  /// Dashpot coefficient per listed pair (dashpot_eta), derived from the masses; refreshed by
  /// prepare_pairs after every neighbour build (empty under the hysteretic law).
  std::vector<double> eta;
  /// Per listed pair: 1 if it touched at the last forces stage (after a build: if it has a
  /// history). A pair whose flag is 0 has a zero history.
  std::vector<std::uint8_t> touched;
  /// The reference gather must skip the pairs whose flag is 0 (their force was not written).
  bool check_touched = false;
  /// No friction and every listed pair's history +0.0 (set by prepare_pairs): the histories
  /// then stay +0.0 until the next build and the pair kernel skips them.
  bool history_zero = false;
  std::vector<Vec3d> sum_force;  ///< Per particle (n): the scatter's sums; all zero outside a step.
  std::vector<Vec3d> sum_ncf;    ///< Per particle (n): sum of n x F_t; zero outside a step.

  /// Whether normal_force[q] is the force of listed pair q at the last forces stage (else the
  /// pair did not touch).
  [[nodiscard]] bool has_force(std::size_t q) const noexcept { return touched[q] != 0; }
};

/// After a neighbour build (or a resume): sizes the per-pair arrays for nb.pairs (the force and
/// n x F_t of every pair only when `stored`: the reference path), and the per-particle sums for
/// p (zeroed when their size changes), and fills the dashpot coefficients, the touched flags
/// (from the histories) and history_zero. Without friction (mu = 0) a history of signed zeros
/// is set to +0.0 here, as the next forces pass would (the same state after that pass).
void prepare_pairs(const ContactLaw& law, double mu, const ParticleStore& p, NeighborState& nb,
                   bool stored, PairForces& out);

/// What a force stage saw: contacts and overlaps (pairs or wall). Counts and maxima only, so
/// that any split of the contacts into pieces, joined in any order, gives the same tally
/// (energies are summed on demand: contact_energy()).
struct ContactTally {
  std::uint64_t contacts = 0;
  double max_overlap = 0.0;        ///< (m)
  double max_overlap_ratio = 0.0;  ///< overlap / smaller target radius
  /// Particle (i of the pair) with the largest overlap ratio; the lowest slot among equals.
  std::uint32_t worst = 0;

  /// r_min: the smaller target radius of the contact. The ratio (a division) is only formed
  /// when it can be a new maximum; the test before it has room for its rounding.
  void add(double overlap, double r_min, std::uint32_t who) noexcept {
    ++contacts;
    if (overlap > max_overlap) max_overlap = overlap;
    if (overlap >= max_overlap_ratio * r_min * (1.0 - 0x1p-40)) offer(overlap / r_min, who);
  }
  void offer(double ratio, std::uint32_t who) noexcept {
    if (ratio > max_overlap_ratio || (ratio == max_overlap_ratio && who < worst)) {
      max_overlap_ratio = ratio;
      worst = who;
    }
  }
  static ContactTally join(ContactTally a, const ContactTally& b) noexcept {
    a.contacts += b.contacts;
    if (b.max_overlap > a.max_overlap) a.max_overlap = b.max_overlap;
    if (b.contacts > 0) a.offer(b.max_overlap_ratio, b.worst);
    return a;
  }
};

/// The pair kernel's arrays as raw pointers (copied into each piece: the kernel's stores cannot
/// alias them, so they stay in registers).
struct PairInputs {
  const double* __restrict x;
  const double* __restrict v;
  const double* __restrict w;
  const double* __restrict rad;
  const double* __restrict target;
  const double* __restrict eta;
  const Pair* __restrict pairs;
  double* __restrict hist;
  double* __restrict normal;   ///< Per pair: the signed normal force.
  double* __restrict force;    ///< Per pair (reference path).
  double* __restrict ncf;      ///< Per pair (reference path).
  double* __restrict acc_f;          ///< Per-particle force sums (the scatter).
  double* __restrict acc_t;          ///< Per-particle n x F_t sums (the scatter).
  std::uint8_t* __restrict touched;  ///< 1 where the pair touched at the last evaluation.
  double lx, ly;
  bool history_zero;  ///< PairForces::history_zero

  static PairInputs of(const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                       PairForces& pf) noexcept;
};

/// The pair kernel over one piece, on the calling thread (pair_forces.cpp). grow_rate (1/s):
/// dR/dt = grow_rate * R_target while growing, else 0. `sparse`: few pairs touch (a gas), so the
/// touching test branches (predictable then) instead of running branch free; bitwise the same
/// results either way.
///
/// pairs_owned: pairs [b, e) in order, each touching pair's force added straight into its two
/// particles' sums (j's, then i's); the pairs with j >= end_j (cross
/// pairs, done on their own: halo.hpp) are left alone (end_j = kNoCross: the last piece, none).
inline constexpr std::uint32_t kNoCross = 0xFFFFFFFFu;
ContactTally pairs_owned(const ContactLaw& law, double mu, double grow_rate, const PairInputs& in,
                         std::size_t b, std::size_t e, std::uint32_t end_j, bool sparse);

/// pairs_stored: pairs [b, e) in order, on the calling thread, each pair's force and n x F_t
/// stored per pair (in.force, in.ncf: zero for the pairs apart), with its normal force, history
/// and flag (the cut's cross pairs on a side's own list: halo.hpp).
ContactTally pairs_stored(const ContactLaw& law, double mu, double grow_rate, const PairInputs& in,
                          std::size_t b, std::size_t e);

/// Reference forces stage: every listed pair in parallel, stored per pair (force, n_cross_ft),
/// for gather_and_kick.
ContactTally compute_pair_forces(const ContactLaw& law, double mu, double grow_rate,
                                 const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                                 bool sparse, PairForces& out);

/// The bottom wall's per-particle contact data (derived, except the history in the state).
struct WallContacts {
  std::vector<double> normal_force;  ///< Applied at the last evaluation (N); 0 when apart.
  /// 1 when the particle touched the wall at the last evaluation: only then has a contact that
  /// opened anything to clear (most particles never touch the wall).
  std::vector<std::uint8_t> touching;
  /// Sizes for n particles; a particle with a wall history is marked touching.
  void prepare(const std::vector<Vec3d>& history);
};

struct GatherTally {
  ContactTally wall;
  KickTally kick;
  RankTally owned;  ///< With a partition: the owned particles' figures (OwnedSums).
  static GatherTally join(GatherTally a, const GatherTally& b) noexcept {
    a.wall = ContactTally::join(a.wall, b.wall);
    a.kick = KickTally::join(a.kick, b.kick);
    a.owned = RankTally::join(a.owned, b.owned);
    return a;
  }
};

/// What the per-particle finish needs besides the sums.
struct FinishArgs {
  const ContactLaw& law;
  double mu_wall, grow_rate, gravity;
  bool kick;  ///< Close the step (half kick, energies); else only store force and torque.
  double dt, max_speed;
  ParticleStore& p;
  std::vector<Vec3d>& wall_history;
  WallContacts& wall;
  /// With a partition: the rank's owned slots. A ghost's sums are cleared and nothing else
  /// (its wall, gravity, kick) is done: the ghost update replaces its state before it is read.
  const std::uint8_t* owned = nullptr;
  /// With a partition: the global slot of every local slot. The closing kick then also makes
  /// the owned particles' figures (GatherTally::owned), in the same pass.
  const std::uint64_t* global_slot = nullptr;
};

/// Reference gather: per particle, the sum of its pair forces through the incidence (j-pairs,
/// then i-pairs, pair order), then the finish: the wall contact (own history per particle),
/// gravity (m g, along -z), and when `kick` the closing half kick of the step (close_kick).
/// Without it (priming a run) only p.force and p.torque are written. Kinetic energies are
/// summed per leaf of kTallyGrain particles in reduce()'s tree.
GatherTally gather_and_kick(const FinishArgs& a, const Incidence& inc, const PairForces& pf);

/// The finish of particles [b, e) (one leaf) from the scatter's sums in pf (which it zeroes).
/// !torque (no friction): the torque sums are not read; the scatter left them +0.0.
GatherTally finish_from_sums(const FinishArgs& a, std::size_t b, std::size_t e, PairForces& pf,
                             bool torque);

/// Per leaf of the layout, the listed pairs whose i it holds that touch now (the geometric test
/// alone: the work estimate of build_pieces).
void count_touching(const PairInputs& in, const PieceLayout& layout,
                    const std::vector<std::uint32_t>& i_start, std::vector<std::uint32_t>& out);

}  // namespace mgcd::dem::detail
