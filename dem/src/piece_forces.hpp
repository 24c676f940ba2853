#pragma once
// The production forces stage over owned pieces (internal; pieces.hpp, halo.hpp): one parallel
// pass in which every piece computes its incoming cross pairs, its interior pairs and its
// outgoing cross pairs, adding each force straight into the sums of the particles it owns, and
// then finishes its particles. Nothing is written that another piece reads in the same pass.

#include <cstdint>
#include <vector>

#include "forces.hpp"
#include "halo.hpp"
#include "pieces.hpp"

namespace mgcd::dem::detail {

/// What the stage returns: the pairs' tally and the finish's.
struct StepTally {
  ContactTally pairs;
  GatherTally finish;
  double halo_seconds = 0.0;    ///< Wall seconds of a halo written by the stage itself.
  double pair_seconds = 0.0;    ///< Thread seconds in the pieces' pair work ...
  double finish_seconds = 0.0;  ///< ... and in their finish (to split the stage's wall time).
};

/// One piece's part of the pass, and where its time went.
struct PieceTally {
  ContactTally pairs;
  GatherTally finish;  ///< Its leaves' finishes, joined (exact: in any order).
  double pair_seconds = 0.0;    ///< Summed over the pieces (thread seconds).
  double finish_seconds = 0.0;  ///< Likewise.
  static PieceTally join(PieceTally a, const PieceTally& b) noexcept {
    a.pairs = ContactTally::join(a.pairs, b.pairs);
    a.finish = GatherTally::join(a.finish, b.finish);
    a.pair_seconds += b.pair_seconds;
    a.finish_seconds += b.finish_seconds;
    return a;
  }
};

/// What the production path keeps between steps: the layout and its halo (valid until the next
/// neighbour build or a change of the cut) and the per-leaf and per-piece tallies.
struct PieceScratch {
  PieceLayout layout;
  CutHalo halo;
  std::vector<PieceTally> own_tally;
  std::vector<std::uint32_t> leaf_touching;
  std::vector<double> leaf_cost;   ///< The cut's estimate of each leaf's work (rebalanced).
  std::vector<double> leaf_scale;  ///< What rebalancing learned: measured over counted work.
  /// Thread seconds of each piece's pass since the cut, and the steps they cover: the measured
  /// balance (the cut never changes the state, so it may follow the clock).
  std::vector<double> piece_seconds;
  std::uint64_t timed_steps = 0;
  std::size_t pieces = 0;  ///< The piece count the layout was built for (0: none yet).
  bool valid = false;
};

/// After `timed_steps` steps on a cut whose slowest piece took more than `tolerance` times the
/// mean: scales each leaf's cost by its piece's measured time per unit of estimate, so that the
/// next cut follows the clock. Returns whether it did (the layout must then be rebuilt).
bool rebalance(PieceScratch& scratch, std::uint64_t min_steps, double tolerance);

/// The stage (see the top of this file). With several pieces it first writes the halo itself
/// when the integrate stage did not (scratch.halo.current), and leaves the halo not current.
StepTally piece_forces(const FinishArgs& a, double mu, const PackingBox& box, NeighborState& nb,
                       bool sparse, PieceScratch& scratch, PairForces& pf);

}  // namespace mgcd::dem::detail
