#include "halo.hpp"

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {

/// Sizes a side for `places` pairs (two particles each).
void size_side(CutHalo::Side& s, std::size_t places, bool dashpot) {
  s.pairs.resize(places);
  s.eta.resize(dashpot ? places : 0);
  s.x.resize(6 * places);
  s.v.resize(6 * places);
  s.w.resize(6 * places);
  s.radius.resize(2 * places);
  s.target.resize(2 * places);
  s.force.resize(3 * places);
  s.ncf.resize(3 * places);
  s.normal.resize(places);
}

/// Place k of a side (k0: its piece's first place) holds pair pr as the side's pair (2(k - k0),
/// 2(k - k0) + 1).
void place(CutHalo::Side& s, std::size_t k, std::size_t k0, const Pair& pr, std::size_t q,
           const std::vector<double>& eta) {
  Pair local = pr;
  local.i = static_cast<std::uint32_t>(2 * (k - k0));
  local.j = local.i + 1;
  s.pairs[k] = local;
  if (!s.eta.empty()) s.eta[k] = eta[q];
}

}  // namespace

void CutHalo::build(const PieceLayout& layout, const PairList& pairs,
                    const std::vector<Vec3d>& history, const std::vector<std::uint8_t>& touched,
                    const std::vector<double>& eta) {
  const std::size_t pieces = layout.pieces();
  current = false;
  if (pieces <= 1) {  // no cross pairs: nothing to export (and no scratch to hold)
    slot.clear();
    first.assign(pieces + 1, 0);
    record.clear();
    ghost_i.clear();
    place_of.clear();
    to.clear();
    to_first.assign(pieces + 1, 0);
    incoming_history.clear();
    incoming_touched.clear();
    in_side = Side{};
    std::vector<std::uint32_t>().swap(mark);
    return;
  }
  if (tasks != pieces) {
    task = std::make_unique<Task[]>(pieces);
    tasks = pieces;
  }
  // Per piece, on its own thread (par::for_pieces, like the passes that use the halo): mark its
  // slots that are the i of a cross pair, then number them in slot order; a slot's record is
  // its number, so each piece's records are a contiguous run in slot order.
  std::vector<std::uint32_t>& at = mark;
  at.resize(layout.n);
  first.assign(pieces + 1, 0);  // each piece's count at m + 1, then their running sums
  par::for_pieces(pieces, [&](std::size_t m) {
    std::fill(at.begin() + layout.first[m], at.begin() + layout.first[m + 1], 0u);
    for (std::uint32_t c = layout.cross_first[m]; c < layout.cross_first[m + 1]; ++c)
      at[pairs[layout.cross[c]].i] = 1;
    std::uint32_t marked = 0;
    for (std::uint32_t s = layout.first[m]; s < layout.first[m + 1]; ++s) marked += at[s];
    first[m + 1] = marked;
  });
  for (std::size_t m = 0; m < pieces; ++m) first[m + 1] += first[m];
  slot.resize(first[pieces]);
  record.resize(slot.size());
  par::for_pieces(pieces, [&](std::size_t m) {
    std::uint32_t e = first[m];
    for (std::uint32_t s = layout.first[m]; s < layout.first[m + 1]; ++s)
      if (at[s] != 0) {
        at[s] = e;
        slot[e++] = s;
      }
  });
  // Each cross pair's record and incoming place, each piece's receivers, the incoming copies
  // of the histories and flags, and the incoming pair list.
  ghost_i.resize(layout.cross_pairs());
  place_of.resize(layout.cross_pairs());
  incoming_history.resize(layout.incoming.size());
  incoming_touched.resize(layout.incoming.size());
  size_side(in_side, layout.incoming.size(), !eta.empty());
  std::vector<std::vector<std::uint32_t>> receivers(pieces);
  par::for_pieces(pieces, [&](std::size_t m) {
    std::vector<std::uint32_t>& r = receivers[m];
    for (std::uint32_t c = layout.cross_first[m]; c < layout.cross_first[m + 1]; ++c) {
      const std::uint32_t j = pairs[layout.cross[c]].j;
      ghost_i[c] = at[pairs[layout.cross[c]].i];
      const auto b = static_cast<std::uint32_t>(
          std::upper_bound(layout.first.begin(), layout.first.end(), j) - layout.first.begin() -
          1);
      if (std::find(r.begin(), r.end(), b) == r.end()) r.push_back(b);
    }
    std::sort(r.begin(), r.end());
    const std::uint32_t k0 = layout.in_first[m];
    for (std::uint32_t k = k0; k < layout.in_first[m + 1]; ++k) {
      const std::uint32_t q = layout.cross[layout.incoming[k]];
      place_of[layout.incoming[k]] = k;
      incoming_history[k] = history[q];
      incoming_touched[k] = touched[q];
      place(in_side, k, k0, pairs[q], q, eta);
    }
  });
  to.clear();
  to_first.assign(1, 0);
  for (const std::vector<std::uint32_t>& r : receivers) {
    to.insert(to.end(), r.begin(), r.end());
    to_first.push_back(static_cast<std::uint32_t>(to.size()));
  }
}

void CutHalo::open_tasks() noexcept {
  for (std::size_t m = 0; m < tasks; ++m) {
    task[m].state.store(0, std::memory_order_relaxed);
    task[m].tally = ContactTally{};
  }
}

void CutHalo::write(const ParticleStore& p, std::size_t m) {
  const double* __restrict x = raw(p.position);
  const double* __restrict v = raw(p.velocity);
  const double* __restrict w = raw(p.omega);
  const double* __restrict r = p.radius.data();
  const double* __restrict t = p.target_radius.data();
  GhostRecord* __restrict out = record.data();
  for (std::uint32_t e = first[m]; e < first[m + 1]; ++e) {
    const std::size_t s = slot[e];
    alignas(64) const double g[16] = {x[3 * s], x[3 * s + 1], x[3 * s + 2], v[3 * s],
                                      v[3 * s + 1], v[3 * s + 2], w[3 * s], w[3 * s + 1],
                                      w[3 * s + 2], r[s], t[s], 0.0, 0.0, 0.0, 0.0, 0.0};
    double* d = reinterpret_cast<double*>(out + e);
#if defined(__SSE2__)
    // Streaming stores: the lines go out whole, without first being fetched from the core
    // that read them last step.
    for (int k = 0; k < 16; k += 2) _mm_stream_pd(d + k, _mm_load_pd(g + k));
#else
    for (int k = 0; k < 16; ++k) d[k] = g[k];
#endif
  }
#if defined(__SSE2__)
  _mm_sfence();  // (streaming stores are not ordered with the call's release)
#endif
}

}  // namespace mgcd::dem::detail
