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
  std::vector<GatherTally>& leaf_tally = scratch.leaf_tally;
  const PairInputs in = PairInputs::of(a.p, box, nb, pf);
  const std::size_t pieces = layout.pieces();
  pf.check_touched = false;
  leaf_tally.resize(layout.leaf.size() - 1);

  // Pass 1: the cross pairs of every piece, stored per pair.
  auto cross_piece = [&](std::size_t m) {
    return pairs_listed(a.law, mu, a.grow_rate, in, layout.cross.data(), layout.cross_first[m],
                        layout.cross_first[m + 1]);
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
      leaf_tally[l] = finish_from_sums(a, layout.leaf[l], layout.leaf[l + 1], pf);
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
    for (std::size_t m = 0; m < pieces; ++m) {
      cross = ContactTally::join(cross, cross_tally[m]);
      own = PieceTally::join(own, own_tally[m]);
    }
  }
  StepTally out;
  out.pairs = ContactTally::join(cross, own.pairs);
  out.finish = par::join_pieces(std::size_t{0}, layout.n, kTallyGrain, leaf_tally, GatherTally{},
                                GatherTally::join);
  out.cross_seconds = cross_seconds;
  out.pair_seconds = own.pair_seconds;
  out.finish_seconds = own.finish_seconds;
  return out;
}

}  // namespace mgcd::dem::detail
