// The production forces stage over owned pieces (piece_forces.hpp): one parallel pass over the
// pieces, so that every particle's sum is made by the one thread that owns it, in increasing
// partner order.
#include "piece_forces.hpp"

#include <algorithm>
#include <chrono>

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point& t) {
  const Clock::time_point now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

}  // namespace

StepTally piece_forces(const FinishArgs& a, double mu, const PackingBox& box, NeighborState& nb,
                       bool sparse, PieceScratch& scratch, PairForces& pf) {
  const PieceLayout& layout = scratch.layout;
  CutHalo& halo = scratch.halo;
  const PairInputs in = PairInputs::of(a.p, box, nb, pf);
  const std::size_t pieces = layout.pieces();
  pf.check_touched = false;

  // Per piece: its incoming cross pairs, its interior pairs, its outgoing cross pairs, each
  // force straight into the sums of the particles it owns; then its finish. (Every cross pair
  // is computed once, for its incoming side: halo.hpp.)
  auto own_piece = [&](std::size_t m) {
    PieceTally t;
    Clock::time_point clock = Clock::now();
    const std::uint32_t end_j = m + 1 < pieces ? layout.first[m + 1] : kNoCross;
    double waited = 0.0;
    if (pieces > 1) waited += incoming_pairs(a.law, mu, a.grow_rate, in, layout, halo, m);
    t.pairs = pairs_owned(a.law, mu, a.grow_rate, in, layout.pair_first[m],
                          layout.pair_first[m + 1], end_j, sparse);
    if (pieces > 1) waited += outgoing_pairs(a.law, mu, a.grow_rate, in, layout, halo, m);
    t.pair_seconds = std::max(0.0, since(clock) - waited);
    for (std::size_t l = layout.leaf_of[m]; l < layout.leaf_of[m + 1]; ++l)
      t.finish = GatherTally::join(
          t.finish, finish_from_sums(a, layout.leaf[l], layout.leaf[l + 1], pf, mu != 0.0));
    t.finish_seconds = since(clock);
    return t;
  };

  PieceTally own;
  double halo_seconds = 0.0;
  if (pieces <= 1) {
    if (pieces == 1) own = own_piece(0);
  } else {
    // Piece m runs on the same thread in every pass and every step (par::for_pieces), so its
    // particles and pairs stay in that core's cache; the tallies are joined in piece order.
    if (!halo.current) {  // (a new cut, or an integrate stage that did not write it)
      Clock::time_point clock = Clock::now();
      par::ProfileLabel label("forces: halo");
      par::for_pieces(pieces, [&](std::size_t m) { halo.write(a.p, m); });
      halo_seconds = since(clock);
    }
    std::vector<PieceTally>& own_tally = scratch.own_tally;
    own_tally.resize(pieces);
    halo.open_tasks();
    {
      par::ProfileLabel label("forces: pieces");
      par::for_pieces(pieces, [&](std::size_t m) { own_tally[m] = own_piece(m); });
    }
    halo.current = false;
    scratch.piece_seconds.resize(pieces, 0.0);
    for (std::size_t m = 0; m < pieces; ++m) {
      // (The cross pairs' tally, from their incoming task: joined in any order, the same.)
      own_tally[m].pairs = ContactTally::join(own_tally[m].pairs, halo.task[m].tally);
      own = PieceTally::join(own, own_tally[m]);
      scratch.piece_seconds[m] += own_tally[m].pair_seconds + own_tally[m].finish_seconds;
    }
    ++scratch.timed_steps;
  }
  StepTally out;
  out.pairs = own.pairs;
  out.finish = own.finish;
  out.halo_seconds = halo_seconds;
  out.pair_seconds = own.pair_seconds;
  out.finish_seconds = own.finish_seconds;
  return out;
}

bool rebalance(PieceScratch& scratch, std::uint64_t min_steps, double tolerance) {
  const PieceLayout& layout = scratch.layout;
  const std::size_t pieces = layout.pieces();
  if (pieces < 2 || scratch.timed_steps < min_steps || scratch.piece_seconds.size() != pieces ||
      scratch.leaf_cost.size() + 1 != layout.leaf.size())
    return false;
  std::vector<double> seconds(pieces, 0.0), cost(pieces, 0.0);
  seconds.swap(scratch.piece_seconds);  // (the timers start again either way)
  scratch.piece_seconds.assign(pieces, 0.0);
  scratch.timed_steps = 0;
  double total_s = 0.0, slowest = 0.0, total_c = 0.0;
  for (std::size_t m = 0; m < pieces; ++m) {
    total_s += seconds[m];
    slowest = std::max(slowest, seconds[m]);
    for (std::size_t l = layout.leaf_of[m]; l < layout.leaf_of[m + 1]; ++l)
      cost[m] += scratch.leaf_cost[l];
    total_c += cost[m];
  }
  if (!(total_s > 0.0) || !(total_c > 0.0) ||
      slowest * static_cast<double>(pieces) <= tolerance * total_s)
    return false;
  for (std::size_t m = 0; m < pieces; ++m) {
    if (!(cost[m] > 0.0) || !(seconds[m] > 0.0)) continue;
    // The piece's measured share over its estimated share: > 1 where the estimate was low.
    const double f = (seconds[m] / total_s) / (cost[m] / total_c);
    for (std::size_t l = layout.leaf_of[m]; l < layout.leaf_of[m + 1]; ++l) {
      scratch.leaf_cost[l] *= f;
      if (l < scratch.leaf_scale.size()) scratch.leaf_scale[l] *= f;
    }
  }
  return true;
}

}  // namespace mgcd::dem::detail
