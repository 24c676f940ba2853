// The cross pairs of the forces stage (halo.hpp), each computed once, for its incoming side: the
// receiving piece's pairs laid out as a pair list of their own (CutHalo::Side: two particles per
// pair, the far i copied from its record, the own j from the particle arrays) go through the
// pair kernel's lanes (pairs_stored: the same operations as for every other pair, so a cross
// pair's force is the one the kernel would give it anywhere, bit for bit); each of the two
// pieces then adds the stored forces into the sums of the end it owns, in pair order.
#include "halo.hpp"

#include <atomic>
#include <chrono>
#include <thread>

namespace mgcd::dem::detail {

namespace {

// Places ahead whose far record is asked for: a record was written by another core since this
// one last read it (a round trip of a few hundred ns here), and the incoming pairs reach their
// far ends in no order the hardware prefetcher follows.
constexpr std::size_t kAhead = 16;

[[gnu::always_inline]] inline void prefetch_record(const GhostRecord* r) noexcept {
  const char* c = reinterpret_cast<const char*>(r);
  __builtin_prefetch(c);
  __builtin_prefetch(c + sizeof(GhostRecord) - 1);
}

/// Particle l of a side from a record.
[[gnu::always_inline]] inline void put(CutHalo::Side& s, std::size_t l,
                                       const GhostRecord& g) noexcept {
  for (int d = 0; d < 3; ++d) {
    s.x[3 * l + d] = g.x[d];
    s.v[3 * l + d] = g.v[d];
    s.w[3 * l + d] = g.w[d];
  }
  s.radius[l] = g.radius;
  s.target[l] = g.target;
}

/// Particle l of a side from the particle arrays (slot k).
[[gnu::always_inline]] inline void put(CutHalo::Side& s, std::size_t l, const PairInputs& in,
                                       std::size_t k) noexcept {
  for (int d = 0; d < 3; ++d) {
    s.x[3 * l + d] = in.x[3 * k + d];
    s.v[3 * l + d] = in.v[3 * k + d];
    s.w[3 * l + d] = in.w[3 * k + d];
  }
  s.radius[l] = in.rad[k];
  s.target[l] = in.target[k];
}

/// A stored cross-pair force f and n x F_t c added to the sums of the pair's end e, as the
/// scatter adds a pair (pair_forces.cpp, add_to_sums): F_j -= f (kToJ) or F_i += f, and c to
/// the torque sum of either end when there is friction.
template <bool kToJ>
[[gnu::always_inline]] inline void add_stored(const PairInputs& in, std::size_t e,
                                              const double* f, const double* c,
                                              bool torque) noexcept {
  double* sf = in.acc_f + 3 * e;
  for (int d = 0; d < 3; ++d) {
    if constexpr (kToJ)
      sf[d] -= f[d];
    else
      sf[d] += f[d];
  }
  if (torque) {
    double* st = in.acc_t + 3 * e;
    for (int d = 0; d < 3; ++d) st[d] += c[d];
  }
}

/// The kernel's inputs over places [k0, ...) of the incoming list, with its histories and flags.
PairInputs side_inputs(CutHalo::Side& s, std::size_t k0, std::vector<Vec3d>& history,
                       std::vector<std::uint8_t>& touched, const PairInputs& in) noexcept {
  return PairInputs{s.x.data() + 6 * k0,
                    s.v.data() + 6 * k0,
                    s.w.data() + 6 * k0,
                    s.radius.data() + 2 * k0,
                    s.target.data() + 2 * k0,
                    s.eta.empty() ? nullptr : s.eta.data() + k0,
                    s.pairs.data() + k0,
                    raw(history) + 3 * k0,
                    s.normal.data() + k0,
                    s.force.data() + 3 * k0,
                    s.ncf.data() + 3 * k0,
                    nullptr,
                    nullptr,
                    touched.data() + k0,
                    in.lx,
                    in.ly,
                    in.history_zero};
}

/// Piece b's incoming pairs through the kernel: the far end (the pair's i) from its record, the
/// own end (j) from the arrays; the forces stored per place, the tally in b's task.
void compute_incoming(const ContactLaw& c, double mu, double grow_rate, const PairInputs& in,
                      const PieceLayout& layout, CutHalo& halo, std::size_t b) {
  const GhostRecord* __restrict record = halo.record.data();
  CutHalo::Side& side = halo.in_side;
  const std::size_t k0 = layout.in_first[b], k1 = layout.in_first[b + 1];
  for (std::size_t k = k0; k < k1; ++k) {
    if (k + kAhead < k1) prefetch_record(record + halo.ghost_i[layout.incoming[k + kAhead]]);
    const std::uint32_t cp = layout.incoming[k];
    put(side, 2 * k, record[halo.ghost_i[cp]]);
    put(side, 2 * k + 1, in, in.pairs[layout.cross[cp]].j);
  }
  ContactTally acc =
      pairs_stored(c, mu, grow_rate,
                   side_inputs(side, k0, halo.incoming_history, halo.incoming_touched, in), 0,
                   k1 - k0);
  // The kernel named the list's particle 2 (k - k0) as the worst: its pair's i. (The tally's
  // pick among equal ratios is the lowest slot; joined over pieces in any order, the same.)
  if (acc.contacts > 0)
    acc.worst = in.pairs[layout.cross[layout.incoming[k0 + acc.worst / 2]]].i;
  halo.task[b].tally = acc;
}

/// Piece b's incoming pairs computed, by this thread if no other has claimed them; returns the
/// seconds spent waiting for another thread's (not the piece's work: the cut's rebalance leaves
/// them out).
double ensure_incoming(const ContactLaw& c, double mu, double grow_rate, const PairInputs& in,
                       const PieceLayout& layout, CutHalo& halo, std::size_t b) {
  std::atomic<std::uint32_t>& state = halo.task[b].state;
  std::uint32_t s = state.load(std::memory_order_acquire);
  if (s == 0 && state.compare_exchange_strong(s, 1, std::memory_order_acquire)) {
    compute_incoming(c, mu, grow_rate, in, layout, halo, b);
    state.store(2, std::memory_order_release);
    return 0.0;
  }
  if (s == 2) return 0.0;
  // Claimed by a thread that is computing them now (it waits on nothing).
  const auto start = std::chrono::steady_clock::now();
  for (unsigned spin = 0; state.load(std::memory_order_acquire) != 2; ++spin)
    if (spin > 1024) std::this_thread::yield();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

double incoming_pairs(const ContactLaw& c, double mu, double grow_rate, const PairInputs& inputs,
                      const PieceLayout& layout, CutHalo& halo, std::size_t m) {
  const PairInputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  const std::size_t k0 = layout.in_first[m], k1 = layout.in_first[m + 1];
  if (k0 == k1) return 0.0;
  const double waited = ensure_incoming(c, mu, grow_rate, in, layout, halo, m);
  const bool torque = mu != 0.0;  // (else the torque sums stay +0.0: pair_forces.cpp)
  const double* __restrict force = halo.in_side.force.data();
  const double* __restrict ncf = halo.in_side.ncf.data();
  const std::uint8_t* __restrict on = halo.incoming_touched.data();
  for (std::size_t k = k0; k < k1; ++k)
    if (on[k] != 0)
      add_stored</*kToJ=*/true>(in, in.pairs[layout.cross[layout.incoming[k]]].j, force + 3 * k,
                                ncf + 3 * k, torque);
  return waited;
}

double outgoing_pairs(const ContactLaw& c, double mu, double grow_rate, const PairInputs& inputs,
                      const PieceLayout& layout, CutHalo& halo, std::size_t m) {
  const PairInputs in = inputs;
  const std::size_t c0 = layout.cross_first[m], c1 = layout.cross_first[m + 1];
  if (c0 == c1) return 0.0;
  double waited = 0.0;
  for (std::uint32_t t = halo.to_first[m]; t < halo.to_first[m + 1]; ++t)
    waited += ensure_incoming(c, mu, grow_rate, in, layout, halo, halo.to[t]);
  const bool torque = mu != 0.0;
  const double* __restrict force = halo.in_side.force.data();
  const double* __restrict ncf = halo.in_side.ncf.data();
  const double* __restrict normal = halo.in_side.normal.data();
  const std::uint8_t* __restrict on = halo.incoming_touched.data();
  const Vec3d* __restrict state = halo.incoming_history.data();
  Vec3d* history = reinterpret_cast<Vec3d*>(in.hist);  // (the list's histories, as raw() made it)
  for (std::size_t cp = c0; cp < c1; ++cp) {
    // The pair's state back into the list's arrays (this piece's lines: pair q lies in its run).
    const std::size_t q = layout.cross[cp], k = halo.place_of[cp];
    history[q] = state[k];
    in.touched[q] = on[k];
    if (on[k] == 0) continue;
    in.normal[q] = normal[k];
    add_stored</*kToJ=*/false>(in, in.pairs[q].i, force + 3 * k, ncf + 3 * k, torque);
  }
  return waited;
}

}  // namespace mgcd::dem::detail
