#pragma once
// The cut's halo (internal): what lets every piece of the forces stage have its cross pairs
// without reading another core's particle arrays or writing anything another piece owns while
// that piece runs (docs/scaling.md, "The forces stage over owned pieces").
//
// A cross pair (i in piece a, j in a later piece b) is computed once, for its *incoming* side b:
// - b computes all its incoming pairs first in its pass (the far end i from a packed record that
//   a wrote after its drift: GhostRecord, two whole cache lines), keeps each pair's history and
//   touched flag in a copy of its own (incoming_history, incoming_touched; made from the list's
//   arrays whenever the cut is made), stores the forces, adds them to its j's sums, then runs
//   its interior pairs;
// - a, after its interior pairs, adds the stored forces to its i's sums and writes each pair's
//   history, flag and normal force back into the list's arrays (pair q lies in a's run of the
//   list, so those lines are a's).
// The incoming pairs of b are a task of their own (ensure_incoming): whichever thread needs them
// first -- b at its start, or a piece that sends pairs to b, at its end -- claims and computes
// them, the others wait until they are done. So a piece never waits on a piece that has not
// started (any number of pieces on any number of threads, one thread included), and the result
// does not depend on which thread computed what.
//
// Each particle therefore still receives its pair forces in increasing partner order (the
// incoming cross pairs, the interior pairs, the outgoing cross pairs: pieces.hpp), and the
// state is the gather's bitwise (tests/dem/test_force_pieces.cpp).

#include <atomic>
#include <memory>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "forces.hpp"
#include "mgcd/dem/particle_store.hpp"
#include "pieces.hpp"

namespace mgcd::dem::detail {

/// One exported particle as the other pieces read it.
struct alignas(64) GhostRecord {
  double x[3], v[3], w[3];
  double radius, target;
  double unused[5];  ///< Two whole cache lines: written with streaming stores (halo.cpp).
};
static_assert(sizeof(GhostRecord) == 128);

struct CutHalo {
  /// Exported slots (the i of every cross pair), grouped by owning piece, increasing: piece m
  /// writes records [first[m], first[m+1]).
  std::vector<std::uint32_t> slot;
  std::vector<std::uint32_t> first;
  std::vector<GhostRecord> record;
  /// Per cross pair c (PieceLayout::cross order): the record of its i, and its incoming place.
  std::vector<std::uint32_t> ghost_i, place_of;
  /// Per piece a: the pieces its outgoing pairs go to, increasing: to[to_first[a] ..
  /// to_first[a+1]).
  std::vector<std::uint32_t> to, to_first;
  /// Per incoming place k (PieceLayout::incoming order): the pair's history and flag.
  std::vector<Vec3d> incoming_history;
  std::vector<std::uint8_t> incoming_touched;

  /// The incoming pairs as a pair list of their own, so that the pair kernel's lanes compute
  /// them (cross_pairs.cpp): the pair of place k joins the list's particles 2k (its i) and
  /// 2k + 1 (its j) -- numbered from the receiving piece's first place -- with the pair's image
  /// shift, and the particles' data are copied in before every pass (i from its record, j from
  /// the particle arrays). The kernel stores one force per place.
  struct Side {
    std::vector<Pair> pairs;
    std::vector<double> eta;                 ///< Per place (the dashpot's; else empty).
    std::vector<double> x, v, w;             ///< 3 per particle.
    std::vector<double> radius, target;      ///< Per particle.
    std::vector<double> force, ncf, normal;  ///< Per place: 3, 3, 1.
  };
  Side in_side;

  /// Per piece, in a pass: its incoming pairs are unclaimed (0), being computed (1), done (2);
  /// and their tally (the contacts, counted once, by the side that computes them).
  struct alignas(64) Task {
    std::atomic<std::uint32_t> state{0};
    ContactTally tally;
  };
  std::unique_ptr<Task[]> task;
  std::size_t tasks = 0;

  /// The records hold this step's particles for the current layout (set by the integrate
  /// stage's writes, cleared by the forces stage and by every new cut).
  bool current = false;
  std::vector<std::uint32_t> mark;  ///< Scratch of build (one entry per particle).

  /// Lists the exports of `layout` and the cross pairs' records, copies the cross pairs'
  /// histories and flags (the list's) into the incoming copies, and lays out the incoming pair
  /// list (eta: the list's dashpot coefficients, or empty).
  void build(const PieceLayout& layout, const PairList& pairs, const std::vector<Vec3d>& history,
             const std::vector<std::uint8_t>& touched, const std::vector<double>& eta);
  /// Piece m's records from the particles (its owner's thread, after the drift), with streaming
  /// stores: the other cores read these lines since the last write, and a plain store would
  /// first fetch each of them back (a round trip of a few hundred ns here).
  void write(const ParticleStore& p, std::size_t m);
  /// Every piece's incoming pairs unclaimed (before a pass, on the calling thread).
  void open_tasks() noexcept;
};

/// Piece m's cross pairs (cross_pairs.cpp), each force added into the sums of the end it owns:
/// - incoming_pairs: the pairs whose j it owns (computed now unless another thread has), in
///   pair order;
/// - outgoing_pairs: the pairs whose i it owns (their receivers' incoming pairs computed now
///   unless done), in pair order; their state written back into the list's arrays.
/// `in` as for pairs_owned; grow_rate as there. Each returns the seconds it waited for another
/// thread's computation of incoming pairs (kept out of the piece's measured time).
double incoming_pairs(const ContactLaw& law, double mu, double grow_rate, const PairInputs& in,
                      const PieceLayout& layout, CutHalo& halo, std::size_t m);
double outgoing_pairs(const ContactLaw& law, double mu, double grow_rate, const PairInputs& in,
                      const PieceLayout& layout, CutHalo& halo, std::size_t m);

}  // namespace mgcd::dem::detail
