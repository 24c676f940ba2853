#pragma once
// The owned pieces of the forces stage (internal). The particles' slots are cut into P
// contiguous pieces; piece m owns the particles [first[m], first[m+1]) and the listed pairs whose
// i it owns: since pairs are sorted by (i, j), those are the contiguous run [pair_first[m],
// pair_first[m+1]) of the list. A pair whose j lies in a later piece is a *cross* pair; every
// other pair of the piece is interior (both ends owned).
//
// Why this order gives the gather's sums bitwise, for any cut (docs/architecture.md, "The
// forces stage"): particle p sums its pairs in increasing partner order -- the pairs (k, p)
// with k < p by increasing k, then the pairs (p, l) by increasing l. For p in piece m those come
// in three groups: the incoming cross pairs (k < first[m]), the interior pairs, the outgoing
// cross pairs (l >= first[m+1]). So the forces stage first computes every cross pair (each
// piece its own, stored per pair), then each piece adds its particles' incoming cross
// contributions, scatters its interior pairs straight into the sums in pair order, and adds its
// outgoing cross contributions. The cut only decides which pairs are stored: it can depend on
// the thread count and on the list without changing one bit of the state.
//
// Pieces are unions of whole *leaves*: the pieces that par::reduce makes of [0, n) with
// kTallyGrain. Sums over particles (the kinetic energy) are made per leaf and joined in that
// reduction's tree, so they do not depend on the cut either.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mgcd/core/pair.hpp"

namespace mgcd::dem::detail {

/// Particles per leaf of the per-particle sums (the grain of their fixed reduction tree).
inline constexpr std::size_t kTallyGrain = 128;

struct PieceLayout {
  std::size_t n = 0;                   ///< Particles the layout was made for.
  std::vector<std::uint32_t> leaf;     ///< Leaf boundaries: leaves + 1 entries, 0 .. n.
  std::vector<std::uint32_t> first;    ///< Piece boundaries (slots): P + 1 entries, 0 .. n.
  std::vector<std::uint32_t> leaf_of;  ///< First leaf of each piece: P + 1 entries.
  std::vector<std::uint32_t> pair_first;  ///< First pair of each piece: P + 1 entries.
  /// Cross pairs of every piece in pair order, grouped by piece: cross[cross_first[m] ..
  /// cross_first[m+1]).
  std::vector<std::uint32_t> cross;
  std::vector<std::uint32_t> cross_first;
  /// The cross pairs whose j a piece owns, as places c in `cross`, increasing (so in pair
  /// order): incoming[in_first[m] .. in_first[m+1]).
  std::vector<std::uint32_t> incoming;
  std::vector<std::uint32_t> in_first;
  std::vector<std::uint32_t> bucket;  ///< Scratch: cross-pair counts per (source, receiver).

  [[nodiscard]] std::size_t pieces() const noexcept {
    return first.empty() ? 0 : first.size() - 1;
  }
  [[nodiscard]] std::size_t cross_pairs() const noexcept { return cross.size(); }
};

/// The leaves of [0, n) (kTallyGrain pieces of the halving split, left to right).
void make_leaves(std::size_t n, PieceLayout& out);

/// The estimated work of each leaf: its listed pairs, touching pairs (leaf_touching: per leaf,
/// the pairs whose i it holds that touch; may be empty) and particles, each with its weight.
void leaf_costs(const std::vector<std::uint32_t>& i_start,
                const std::vector<std::uint32_t>& leaf_touching, const PieceLayout& layout,
                std::vector<double>& out);

/// Cuts the particles into `pieces` pieces of whole leaves (fewer if there are fewer leaves)
/// with about equal cost (leaf_cost, per leaf), then lists the cross pairs and each piece's
/// incoming ones. i_start: the incidence's first pair of every particle (n + 1 entries).
void build_pieces(std::size_t pieces, const PairList& pairs,
                  const std::vector<std::uint32_t>& i_start, const std::vector<double>& leaf_cost,
                  PieceLayout& out);

}  // namespace mgcd::dem::detail
