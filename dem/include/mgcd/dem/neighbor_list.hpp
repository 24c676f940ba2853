#pragma once
/// Verlet neighbour list over the core multigrid detector, with the tangential history of every
/// listed pair and the CSR incidence the force gather walks.
///
/// A build lists each sphere k with a listed radius L_k = R_k + m_k + skin/2 (m_k >= 0: its speed
/// margin, SpeedMargins; 0 for most particles): its box is the cube of half-side L_k, and a pair
/// is listed when the listed spheres overlap. ref_radius keeps R_k + m_k. With d_k = particle
/// k's displacement plus radius growth since the build, less m_k, a pair not listed has a gap
/// above skin - d_i - d_j > 0 (triangle inequality), so the list stays valid while d_i + d_j <=
/// skin for every pair: while the two largest d_k sum to at most the skin (RebuildTest). History
/// is carried from the old list to the new one by merging the two (i, j)-sorted lists (O(P),
/// parallel over fixed blocks).
///
/// Threading contract: one caller at a time; the work inside runs on the caller's arena through
/// mgcd::par, and every result is the same for any thread count.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mgcd/core/detector.hpp"
#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/pair.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

/// When the neighbour list is rebuilt (d_k: particle k's displacement plus radius growth since
/// the last build). Both keep every touching pair listed; the first is the exact bound.
enum class RebuildTest : std::uint8_t {
  /// The two largest d_k sum to more than the skin: no pair can have closed its skin before.
  /// A few fast particles (a rattler, a ball shot into a bed) then cost half as many builds.
  kTwoLargest,
  /// Some d_k exceeds skin / 2 (the classic Verlet test; sufficient, earlier).
  kHalfSkin,
};

/// Speed margins: a particle faster than the reference speed v_ref (the `quantile` of all
/// speeds at the build) is listed with the margin m_k = skin/2 (|v_k| / v_ref - 1) on top of the
/// skin/2 every particle has, so it needs as long as a particle at v_ref to use its margin up, and
/// a few fast particles (falling grains, rattlers) do not expire the list of the whole bed.
/// (v_ref = 0, most particles at rest: every moving one gets the largest margin.) m_k is capped
/// at (max_ratio - 1) skin/2, and so that the listed radius stays below a quarter of the shorter
/// periodic side (one image per listed pair). Every touching pair stays listed whatever the
/// margins are (they only trade listed pairs against builds); quantile <= 0 or >= 1, or
/// max_ratio <= 1, lists every particle with skin/2 alone.
struct SpeedMargins {
  double quantile = 0.9;
  double max_ratio = 8.0;
};

/// The speed margin m_k a build gives a particle of this speed and radius (v_ref < 0: none),
/// as NeighborList::rebuild computes it (one definition: a distributed run sizes its ghost
/// shell with it).
[[nodiscard]] double speed_margin(double speed, double radius, double v_ref, double skin,
                                  const SpeedMargins& margins, const PackingBox& box) noexcept;

/// The list's part of a run's state: plain vectors, what a checkpoint must store.
struct NeighborState {
  PairList pairs;                    ///< Sorted by (i, j), i < j; shift = periodic image of j.
  std::vector<Vec3d> history;        ///< Tangential spring xi_s per pair (m); 0 when not touching.
  std::vector<Vec3d> ref_position;   ///< Positions at the last build (after wrapping).
  std::vector<double> ref_radius;    ///< R_k + m_k at the last build (listed radius - skin/2).
  std::uint64_t builds = 0;          ///< Builds so far (the first one included).
  std::uint64_t detector_pairs = 0;  ///< Box pairs the detector reported at the last build.
};

/// Each particle's pairs, in the fixed order in which its pair forces are summed: first the
/// pairs where it is j, then those where it is i, each in increasing pair order. Pairs are
/// sorted by i, so particle k's i-pairs are the run q in [i_start[k], i_start[k + 1]); its
/// j-pairs are j_pairs[j_start[k] .. j_start[k + 1]) (built only when asked for:
/// NeighborList::set_j_incidence; the forces stage's pieces need the i-runs alone).
struct Incidence {
  std::vector<std::uint32_t> i_start;  ///< n + 1 entries.
  std::vector<std::uint32_t> j_start;  ///< n + 1 entries, or none.
  std::vector<std::uint32_t> j_pairs;  ///< Pair indices sorted by (j, pair index), or none.
};

/// A pair list and a history array to use as scratch (NeighborList::spare_pair_buffers).
struct PairBuffers {
  PairList& pairs;
  std::vector<Vec3d>& history;
};

class NeighborList {
 public:
  explicit NeighborList(const DetectorOptions& options = {},
                        MultigridBinning binning = MultigridBinning::kSingleInsert);
  ~NeighborList();
  NeighborList(NeighborList&&) noexcept;
  NeighborList& operator=(NeighborList&&) noexcept;

  /// Wraps x, y of every particle into the box, detects the candidate pairs of the current
  /// positions and radii, keeps those within R_i + R_j + skin, carries the history of pairs
  /// that were listed before, and rebuilds the incidence. On a detector error the state is left
  /// as it was and the message says why.
  [[nodiscard]] std::string rebuild(ParticleStore& particles, const PackingBox& box, double skin,
                                    NeighborState& state, const SpeedMargins& margins = {});

  /// Rebuilds only the incidence of state.pairs (after a checkpoint is loaded).
  void rebuild_incidence(const NeighborState& state, std::size_t n);
  /// Whether builds make the j-pairs of the incidence too (off by default).
  void set_j_incidence(bool on);
  /// The margins' reference speed of the next builds, instead of the quantile of this list's
  /// own particles (a distributed run passes the quantile of all ranks' particles); a negative
  /// value: no margins; nullopt (the default): the list's own quantile.
  void set_reference_speed(std::optional<double> v_ref) noexcept { v_ref_override_ = v_ref; }
  /// The next builds list only pairs with an end k where keep[k] != 0 (a distributed rank's
  /// owned particles: a pair of two ghosts gives no force the rank keeps); empty (the default):
  /// every pair. The mask has one entry per particle of the build, and stays the caller's: it
  /// must live until the build that reads it.
  void set_pair_mask(std::span<const std::uint8_t> keep) noexcept { pair_mask_ = keep; }
  /// After a checkpoint is loaded: the incidence, and the detector run again on the last
  /// build's boxes (from ref_position and ref_radius), so that detect_stats() and
  /// native_levels() describe the list from the first step on. The list itself is not touched.
  void restore(const NeighborState& state, std::size_t n, const PackingBox& box, double skin);
  /// The multigrid level each particle's box was native to at the last build (slot order): an
  /// index into detect_stats().levels, 0 = coarsest (Detector::native_levels).
  void native_levels(std::vector<std::uint8_t>& out) const { detector_->native_levels(out); }

  /// The list's second pair and history arrays, into which a build writes the new list before
  /// swapping it in: between builds they hold nothing anyone reads, so a caller may use them
  /// as scratch (and leave them in any state) until the next build.
  [[nodiscard]] PairBuffers spare_pair_buffers() noexcept { return {new_pairs_, new_history_}; }

  [[nodiscard]] const Incidence& incidence() const noexcept { return incidence_; }
  /// Statistics of the last detector call (levels, cell sizes, seconds).
  [[nodiscard]] const DetectStats& detect_stats() const noexcept;

 private:
  void build_incidence(const PairList& pairs, std::size_t n);
  void build_i_starts(const PairList& pairs, std::size_t n);
  void build_j_incidence(const PairList& pairs, std::size_t n);
  /// v_ref of the margins (< 0: no margins).
  double reference_speed(const ParticleStore& p, const SpeedMargins& margins);

  std::unique_ptr<Detector> detector_;
  std::vector<Aabb> boxes_;
  PairList new_pairs_;  ///< The detector's output (the new list), then the old list's arrays.
  std::vector<Vec3d> new_history_;
  std::vector<Vec3d> new_ref_position_;  ///< Filled by the wrap pass, swapped in on success.
  std::vector<double> new_ref_radius_;
  std::vector<double> speed_;  ///< The speeds at a build, for the margins' reference speed.
  std::vector<std::uint32_t> j_cursor_;  ///< Counting sort by j: a row of n + 1 per piece.
  Incidence incidence_;
  bool j_incidence_ = false;
  std::optional<double> v_ref_override_;
  std::span<const std::uint8_t> pair_mask_;
};

}  // namespace mgcd::dem
