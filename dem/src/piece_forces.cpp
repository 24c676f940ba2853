// The production forces stage over owned pieces (pieces.hpp, forces.hpp): two parallel passes
// over the pieces, the cross pairs and then everything else, so that every particle's sum is
// made by the one thread that owns it, in increasing partner order.
#include <algorithm>
#include <chrono>

#include "forces.hpp"
#include "lanes.hpp"
#include "mgcd/core/parallel.hpp"
#include "pieces.hpp"

namespace mgcd::dem::detail {

namespace {

/// Adds the stored forces of the cross pairs c in [c0, c1) (PieceLayout::cross order; their
/// pairs cross[c]) whose touched flag is set to one end's sums: to j's (the incoming cross
/// pairs, through `slots`, the list of c's) or to i's (the outgoing ones, c itself).
template <bool kToJ>
void add_stored(const PairInputs& inputs, const std::uint32_t* cross, const std::uint32_t* slots,
                std::size_t c0, std::size_t c1) {
  const PairInputs in = inputs;
  for (std::size_t k = c0; k < c1; ++k) {
    const std::size_t c = kToJ ? slots[k] : k;
    const std::size_t q = cross[c];
    if (!in.touched[q]) continue;  // apart: its +0.0 would change no sum
    const Pair pr = in.pairs[q];
    const std::size_t to = kToJ ? pr.j : pr.i;
    double* f = in.acc_f + 3 * to;
    double* t = in.acc_t + 3 * to;
    const double* fc = in.cross_f + 3 * c;
    const double* tc = in.cross_t + 3 * c;
    if constexpr (kToJ) {
      f[0] -= fc[0];
      f[1] -= fc[1];
      f[2] -= fc[2];
    } else {
      f[0] += fc[0];
      f[1] += fc[1];
      f[2] += fc[2];
    }
    t[0] += tc[0];
    t[1] += tc[1];
    t[2] += tc[2];
  }
}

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
  const PairInputs in = PairInputs::of(a.p, box, nb, pf);
  const std::size_t pieces = layout.pieces();
  pf.check_touched = false;

  // Pass 1: the cross pairs of every piece, stored per pair.
  // Pass 1 writes nothing a piece owns (only the cross pairs' buffers, histories and flags), so
  // its pairs are shared out evenly, whichever piece they belong to: the last piece has none of
  // its own (cross pairs point forward), and with two pieces all would fall to the first.
  auto cross_piece = [&](std::size_t m) {
    const std::size_t c = layout.cross.size();
    return pairs_listed(a.law, mu, a.grow_rate, in, layout.cross.data(), c * m / pieces,
                        c * (m + 1) / pieces);
  };
  // Pass 2: incoming cross pairs, the interior scatter, outgoing cross pairs, the finish.
  auto own_piece = [&](std::size_t m) {
    PieceTally t;
    Clock::time_point clock = Clock::now();
    add_stored<true>(in, layout.cross.data(), layout.incoming.data(), layout.in_first[m],
                     layout.in_first[m + 1]);
    const std::uint32_t end_j = m + 1 < pieces ? layout.first[m + 1] : kNoCross;
    t.pairs = pairs_owned(a.law, mu, a.grow_rate, in, layout.pair_first[m],
                          layout.pair_first[m + 1], end_j, sparse);
    add_stored<false>(in, layout.cross.data(), nullptr, layout.cross_first[m],
                      layout.cross_first[m + 1]);
    t.pair_seconds = since(clock);
    for (std::size_t l = layout.leaf_of[m]; l < layout.leaf_of[m + 1]; ++l)
      t.finish = GatherTally::join(
          t.finish, finish_from_sums(a, layout.leaf[l], layout.leaf[l + 1], pf, mu != 0.0));
    t.finish_seconds = since(clock);
    return t;
  };

  ContactTally cross;
  PieceTally own;
  double cross_seconds = 0.0;
  if (pieces <= 1) {
    if (pieces == 1) own = own_piece(0);
  } else {
    // Piece m runs on the same thread in both passes and every step (par::for_pieces), so its
    // particles and pairs stay in that core's cache; the tallies are joined in piece order.
    std::vector<ContactTally>& cross_tally = scratch.cross_tally;
    std::vector<PieceTally>& own_tally = scratch.own_tally;
    cross_tally.resize(pieces);
    own_tally.resize(pieces);
    Clock::time_point clock = Clock::now();
    {
      par::ProfileLabel label("forces: cross pairs");
      par::for_pieces(pieces, [&](std::size_t m) { cross_tally[m] = cross_piece(m); });
    }
    cross_seconds = since(clock);
    {
      par::ProfileLabel label("forces: pieces");
      par::for_pieces(pieces, [&](std::size_t m) { own_tally[m] = own_piece(m); });
    }
    scratch.piece_seconds.resize(pieces, 0.0);
    for (std::size_t m = 0; m < pieces; ++m) {
      cross = ContactTally::join(cross, cross_tally[m]);
      own = PieceTally::join(own, own_tally[m]);
      scratch.piece_seconds[m] += own_tally[m].pair_seconds + own_tally[m].finish_seconds;
    }
    ++scratch.timed_steps;
  }
  StepTally out;
  out.pairs = ContactTally::join(cross, own.pairs);
  out.finish = own.finish;
  out.cross_seconds = cross_seconds;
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
