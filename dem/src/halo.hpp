#pragma once
// The cut's halo (internal): what lets every piece of the forces stage compute its cross pairs
// itself, without reading another core's particle arrays or writing anything another piece
// owns (docs/scaling.md, "The forces stage over owned pieces").
//
// A cross pair (i in piece a, j in a later piece b) is computed twice, once by each side, from
// the same numbers in the same operations, so both sides see the same force bit for bit:
// - a (the *outgoing* side) adds it to i's sums after its interior pairs, and writes the pair's
//   history, touched flag and normal force in the list's arrays (pair q lies in a's run of the
//   list, so those lines are a's);
// - b (the *incoming* side) adds it to j's sums before its interior pairs, and keeps the pair's
//   history and touched flag in a copy of its own (incoming_history, incoming_touched), made
//   from the list's arrays whenever the cut is made; both copies then evolve in step.
// Each reads the other end's position, velocity, spin and radius from a packed record written
// once per step by its owner (GhostRecord: two whole cache lines), not from four arrays whose
// lines the owner writes twice a step.
//
// Each particle therefore still receives its pair forces in increasing partner order (the
// incoming cross pairs, the interior pairs, the outgoing cross pairs: pieces.hpp), and the
// state is the gather's bitwise (tests/dem/test_force_pieces.cpp).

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
  /// Exported slots (every end of a cross pair), grouped by owning piece, increasing:
  /// piece m writes records [first[m], first[m+1]).
  std::vector<std::uint32_t> slot;
  std::vector<std::uint32_t> first;
  std::vector<GhostRecord> record;
  /// Per cross pair c (PieceLayout::cross order): the records of its i and of its j.
  std::vector<std::uint32_t> ghost_i, ghost_j;
  /// Per incoming place k (PieceLayout::incoming order): the incoming side's history and flag.
  std::vector<Vec3d> incoming_history;
  std::vector<std::uint8_t> incoming_touched;
  /// Per outgoing place c (PieceLayout::cross order): the outgoing side's history and flag, the
  /// list's copied in when the cut is made and copied back to the list after every pass.
  std::vector<Vec3d> outgoing_history;
  std::vector<std::uint8_t> outgoing_touched;

  /// One side's cross pairs as a pair list of their own, so that the pair kernel's lanes
  /// compute them (cross_pairs.cpp): the pair of place k joins the side's particles 2k (its i)
  /// and 2k + 1 (its j) -- numbered from the piece's first place -- with the pair's image shift,
  /// and the particles' data are copied in before every pass (one end from the particle arrays,
  /// the other from its record). The kernel stores one force per place.
  struct Side {
    std::vector<Pair> pairs;
    std::vector<double> eta;                 ///< Per place (the dashpot's; else empty).
    std::vector<double> x, v, w;             ///< 3 per particle.
    std::vector<double> radius, target;      ///< Per particle.
    std::vector<double> force, ncf, normal;  ///< Per place: 3, 3, 1.
  };
  Side in_side, out_side;
  /// The records hold this step's particles for the current layout (set by the integrate
  /// stage's writes, cleared by the forces stage and by every new cut).
  bool current = false;
  std::vector<std::uint32_t> mark;  ///< Scratch of build (one entry per particle).

  /// Lists the exports of `layout` and the cross pairs' records, copies the cross pairs'
  /// histories and flags (the list's, as the outgoing sides left them) into both sides' copies,
  /// and lays out the sides' pair lists (eta: the list's dashpot coefficients, or empty).
  void build(const PieceLayout& layout, const PairList& pairs, const std::vector<Vec3d>& history,
             const std::vector<std::uint8_t>& touched, const std::vector<double>& eta);
  /// Piece m's records from the particles (its owner's thread, after the drift), with streaming
  /// stores: the other cores read these lines since the last write, and a plain store would
  /// first fetch each of them back (a round trip of a few hundred ns here).
  void write(const ParticleStore& p, std::size_t m);
};

/// Piece m's cross pairs from its side (cross_pairs.cpp), through the pair kernel on the side's
/// own pair list (CutHalo::Side), each force then added into the sums of the end it owns:
/// - incoming_pairs: the pairs whose j it owns, in pair order; their state in the halo's copies;
///   no tally (the outgoing side counts the contact);
/// - outgoing_pairs: the pairs whose i it owns, in pair order; their state in the halo's copies,
///   copied back into the list's arrays (history, flag, normal force).
/// `in` as for pairs_owned; grow_rate as there.
void incoming_pairs(const ContactLaw& law, double mu, double grow_rate, const PairInputs& in,
                    const PieceLayout& layout, CutHalo& halo, std::size_t m);
ContactTally outgoing_pairs(const ContactLaw& law, double mu, double grow_rate,
                            const PairInputs& in, const PieceLayout& layout, CutHalo& halo,
                            std::size_t m);

}  // namespace mgcd::dem::detail
