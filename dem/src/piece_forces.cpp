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

/// Adds the stored forces of the pairs list[0 .. count) whose touched flag is set to one end's
/// sums: to j's (sign -1: the incoming cross pairs) or to i's (+1: the outgoing ones).
template <bool kToJ>
void add_stored(const PairInputs& inputs, const std::uint32_t* list, std::size_t count) {
  const PairInputs in = inputs;
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t q = list[c];
    if (!in.touched[q]) continue;  // apart: its +0.0 would change no sum
    const Pair pr = in.pairs[q];
    const std::size_t k = kToJ ? pr.j : pr.i;
    double* f = in.acc_f + 3 * k;
    double* t = in.acc_t + 3 * k;
    const double* fq = in.force + 3 * q;
    const double* cq = in.ncf + 3 * q;
    if constexpr (kToJ) {
      f[0] -= fq[0];
      f[1] -= fq[1];
      f[2] -= fq[2];
    } else {
      f[0] += fq[0];
      f[1] += fq[1];
      f[2] += fq[2];
    }
    t[0] += cq[0];
    t[1] += cq[1];
    t[2] += cq[2];
  }
}

/// One piece's part of a step, and where its time went.
struct PieceTally {
  ContactTally pairs;
  double pair_seconds = 0.0;    ///< Summed over the pieces (thread seconds).
  double finish_seconds = 0.0;  ///< Likewise.
  static PieceTally join(PieceTally a, const PieceTally& b) noexcept {
    a.pairs = ContactTally::join(a.pairs, b.pairs);
    a.pair_seconds += b.pair_seconds;
    a.finish_seconds += b.finish_seconds;
    return a;
  }
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point& t) {
  const Clock::time_point now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

}  // namespace

StepTally piece_forces(const FinishArgs& a, double mu, const PackingBox& box, NeighborState& nb,
                       bool sparse, const PieceLayout& layout, PairForces& pf,
                       std::vector<GatherTally>& leaf_tally) {
  const PairInputs in = PairInputs::of(a.p, box, nb, pf);
  const std::size_t pieces = layout.pieces();
  pf.check_touched = false;
  leaf_tally.resize(layout.leaf.size() - 1);

  // Pass 1: the cross pairs of every piece, stored per pair.
  auto cross_piece = [&](std::size_t m) {
    const std::uint32_t c0 = layout.cross_first[m], c1 = layout.cross_first[m + 1];
    return pairs_listed(a.law, mu, a.grow_rate, in, layout.cross.data() + c0, c1 - c0);
  };
  // Pass 2: incoming cross pairs, the interior scatter, outgoing cross pairs, the finish.
  auto own_piece = [&](std::size_t m) {
    PieceTally t;
    Clock::time_point clock = Clock::now();
    const std::uint32_t i0 = layout.in_first[m], i1 = layout.in_first[m + 1];
    add_stored<true>(in, layout.incoming.data() + i0, i1 - i0);
    const std::uint32_t end_j = m + 1 < pieces ? layout.first[m + 1] : kNoCross;
    t.pairs = pairs_owned(a.law, mu, a.grow_rate, in, layout.pair_first[m],
                          layout.pair_first[m + 1], end_j, sparse);
    const std::uint32_t c0 = layout.cross_first[m], c1 = layout.cross_first[m + 1];
    add_stored<false>(in, layout.cross.data() + c0, c1 - c0);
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
    Clock::time_point clock = Clock::now();
    cross = par::reduce(
        std::size_t{0}, pieces, 1, ContactTally{},
        [&](std::size_t b, std::size_t e, ContactTally acc) {
          for (std::size_t m = b; m < e; ++m) acc = ContactTally::join(acc, cross_piece(m));
          return acc;
        },
        ContactTally::join);
    cross_seconds = since(clock);
    own = par::reduce(
        std::size_t{0}, pieces, 1, PieceTally{},
        [&](std::size_t b, std::size_t e, PieceTally acc) {
          for (std::size_t m = b; m < e; ++m) acc = PieceTally::join(acc, own_piece(m));
          return acc;
        },
        PieceTally::join);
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
