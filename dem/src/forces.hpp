#pragma once
// The force stages of one step (internal): per-pair forces in parallel, written per pair; then
// the per-particle gather through the CSR incidence in a fixed order, with the bottom wall and
// gravity. Both are bitwise the same for any thread count.

#include <cstdint>
#include <vector>

#include "integrator.hpp"
#include "mgcd/dem/contact_model.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/neighbor_list.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem::detail {

/// Per-pair results of the forces stage, indexed like NeighborState::pairs.
struct PairForces {
  std::vector<Vec3d> force;       ///< On i (N); zero for pairs that do not touch.
  std::vector<Vec3d> n_cross_ft;  ///< n x F_t (N); zero for pairs that do not touch.
  /// Dashpot coefficient per listed pair (dashpot_eta), derived from the masses; refreshed by
  /// prepare_pairs after every neighbour build (empty under the hysteretic law).
  std::vector<double> eta;
  /// Smaller target radius of each listed pair (the overlap guard's scale).
  std::vector<double> r_min;

  /// Per listed pair: 1 if it touched at the last forces stage (after a build: if it has a
  /// history). A pair whose flag is 0 has a zero history. force[q] is pair q's force where the
  /// flag is 1; elsewhere it is zero only after a dense pass outside scatter mode (see
  /// check_touched).
  std::vector<std::uint8_t> touched;
  // Scatter mode (one thread): the forces stage adds each touching pair's force straight into
  // its two particles' sums, in the gather's order, and the gather only reads them (bitwise the
  // same result, without writing and re-reading a force per listed pair); n_cross_ft is not
  // written.
  bool scattered = false;        ///< The last forces stage ran in scatter mode.
  bool check_touched = false;    ///< The gather must skip the pairs whose flag is 0.
  std::vector<Vec3d> sum_force;  ///< Per particle (n); all zero outside a step.
  std::vector<Vec3d> sum_ncf;    ///< Per particle (n): sum of n x F_t; zero outside.

  /// Whether force[q] is the force of listed pair q at the last forces stage (else the pair did
  /// not touch).
  [[nodiscard]] bool has_force(std::size_t q) const noexcept { return touched[q] != 0; }
};

/// After a neighbour build (or a resume): sizes the per-pair arrays for nb.pairs (and the
/// per-particle sums for p, zeroed when their size changes) and fills the dashpot coefficients,
/// the pairs' smaller target radii and the touched flags (from the histories).
void prepare_pairs(const ContactLaw& law, const ParticleStore& p, const NeighborState& nb,
                   PairForces& out);

/// What a force stage saw: contacts and overlaps (pairs or wall).
struct ContactTally {
  std::uint64_t contacts = 0;
  double max_overlap = 0.0;        ///< (m)
  double sum_overlap = 0.0;        ///< (m)
  double max_overlap_ratio = 0.0;  ///< overlap / smaller target radius
  double elastic_energy = 0.0;     ///< 1/2 k_n xi_n^2 + 1/2 k_s |xi_s|^2 (J)
  std::uint32_t worst = 0;         ///< Particle (i of the pair) with the largest overlap ratio.

  /// r_min: the smaller target radius of the contact. The ratio (a division) is only formed
  /// when it can be a new maximum.
  void add(double overlap, double r_min, double energy, std::uint32_t who) noexcept {
    ++contacts;
    sum_overlap += overlap;
    elastic_energy += energy;
    if (overlap > max_overlap) max_overlap = overlap;
    if (overlap > max_overlap_ratio * r_min) {
      max_overlap_ratio = overlap / r_min;
      worst = who;
    }
  }
  static ContactTally join(ContactTally a, const ContactTally& b) noexcept {
    a.contacts += b.contacts;
    a.sum_overlap += b.sum_overlap;
    a.elastic_energy += b.elastic_energy;
    if (b.max_overlap > a.max_overlap) a.max_overlap = b.max_overlap;
    if (b.max_overlap_ratio > a.max_overlap_ratio) {
      a.max_overlap_ratio = b.max_overlap_ratio;
      a.worst = b.worst;
    }
    return a;
  }
};

/// Forces stage: every listed pair, in parallel; updates the pairs' tangential history.
/// grow_rate (1/s): dR/dt = grow_rate * R_target (1 / (growing_steps dt) while growing, else 0).
/// `sparse`: few pairs touch (a gas), so the touching test branches (predictable then) instead
/// of running branch free; the results are bitwise the same either way. `scatter`: scatter
/// mode (see PairForces; on the calling thread only -- for runs on one thread).
ContactTally compute_pair_forces(const ContactLaw& law, double mu, double grow_rate,
                                 const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                                 bool sparse, bool scatter, PairForces& out);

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
};

/// Gather stage: per particle, the sum of its pair forces in incidence order (in scatter mode the
/// sums the forces stage made, which it zeroes for the next step), then the wall
/// contact (own history per particle), then gravity (m g, along -z); then, when `kick`, the
/// closing half kick of the step (close_kick), so the particle is touched once. Without it
/// (priming a run) only p.force and p.torque are written.
GatherTally gather_and_kick(const ContactLaw& law, double mu_wall, double grow_rate, double gravity,
                            bool kick, double dt, double max_speed, const Incidence& inc,
                            PairForces& pf, ParticleStore& p, std::vector<Vec3d>& wall_history,
                            WallContacts& wall);

}  // namespace mgcd::dem::detail
