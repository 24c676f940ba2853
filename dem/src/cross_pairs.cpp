// The cross pairs of the forces stage, each computed by the piece of one of its ends from the
// cut's halo (halo.hpp). Each side lays its pairs out as a pair list of its own (CutHalo::Side:
// two particles per pair, copied in from the particle arrays and the records), runs the pair
// kernel's lanes over it (pairs_stored: the same operations as for every other pair, so a cross
// pair's force is the one the kernel would give it anywhere, on either side, bit for bit), and
// then adds the stored forces into the sums of the ends it owns, in pair order.
#include "halo.hpp"

namespace mgcd::dem::detail {

namespace {

// Places ahead whose far record is asked for: a record was written by another core since this
// one last read it (a round trip of a few hundred ns here), and the outgoing pairs reach their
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

/// The kernel's inputs over places [k0, ...) of a side, with the side's history and flags.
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

}  // namespace

void incoming_pairs(const ContactLaw& c, double mu, double grow_rate, const PairInputs& inputs,
                    const PieceLayout& layout, CutHalo& halo, std::size_t m) {
  const PairInputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  const bool torque = mu != 0.0;  // (else the torque sums stay +0.0: pair_forces.cpp)
  const GhostRecord* __restrict record = halo.record.data();
  CutHalo::Side& side = halo.in_side;
  const std::size_t k0 = layout.in_first[m], k1 = layout.in_first[m + 1];
  if (k0 == k1) return;
  // The far end (the pair's i) from its record, the own end (j) from the arrays.
  for (std::size_t k = k0; k < k1; ++k) {
    if (k + kAhead < k1) prefetch_record(record + halo.ghost_i[layout.incoming[k + kAhead]]);
    const std::uint32_t cp = layout.incoming[k];
    put(side, 2 * k, record[halo.ghost_i[cp]]);
    put(side, 2 * k + 1, in, in.pairs[layout.cross[cp]].j);
  }
  // (No tally: the outgoing side counts the contact.)
  (void)pairs_stored(c, mu, grow_rate,
                     side_inputs(side, k0, halo.incoming_history, halo.incoming_touched, in), 0,
                     k1 - k0);
  const double* __restrict force = side.force.data();
  const double* __restrict ncf = side.ncf.data();
  const std::uint8_t* __restrict on = halo.incoming_touched.data();
  for (std::size_t k = k0; k < k1; ++k) {
    if (on[k] == 0) continue;
    const std::size_t j = in.pairs[layout.cross[layout.incoming[k]]].j;
    double* f = in.acc_f + 3 * j;
    f[0] -= force[3 * k];
    f[1] -= force[3 * k + 1];
    f[2] -= force[3 * k + 2];
    if (torque) {
      double* t = in.acc_t + 3 * j;
      t[0] += ncf[3 * k];
      t[1] += ncf[3 * k + 1];
      t[2] += ncf[3 * k + 2];
    }
  }
}

ContactTally outgoing_pairs(const ContactLaw& c, double mu, double grow_rate,
                            const PairInputs& inputs, const PieceLayout& layout, CutHalo& halo,
                            std::size_t m) {
  const PairInputs in = inputs;
  const bool torque = mu != 0.0;
  const GhostRecord* __restrict record = halo.record.data();
  CutHalo::Side& side = halo.out_side;
  const std::size_t c0 = layout.cross_first[m], c1 = layout.cross_first[m + 1];
  if (c0 == c1) return ContactTally{};
  // The own end (the pair's i) from the arrays, the far end (j) from its record.
  for (std::size_t cp = c0; cp < c1; ++cp) {
    if (cp + kAhead < c1) prefetch_record(record + halo.ghost_j[cp + kAhead]);
    put(side, 2 * cp, in, in.pairs[layout.cross[cp]].i);
    put(side, 2 * cp + 1, record[halo.ghost_j[cp]]);
  }
  ContactTally acc =
      pairs_stored(c, mu, grow_rate,
                   side_inputs(side, c0, halo.outgoing_history, halo.outgoing_touched, in), 0,
                   c1 - c0);
  // The kernel named the side's particle 2 (cp - c0) as the worst: its pair's i. (Places run in
  // pair order, so their i do not decrease: the lowest slot among equals stays the lowest.)
  if (acc.contacts > 0) acc.worst = in.pairs[layout.cross[c0 + acc.worst / 2]].i;
  const double* __restrict force = side.force.data();
  const double* __restrict ncf = side.ncf.data();
  const double* __restrict normal = side.normal.data();
  const std::uint8_t* __restrict on = halo.outgoing_touched.data();
  Vec3d* history = reinterpret_cast<Vec3d*>(in.hist);  // (the list's histories, as raw() made it)
  for (std::size_t cp = c0; cp < c1; ++cp) {
    // The pair's state back into the list's arrays (its piece's lines: pair q lies in its run).
    const std::size_t q = layout.cross[cp];
    history[q] = halo.outgoing_history[cp];
    in.touched[q] = on[cp];
    if (on[cp] == 0) continue;
    in.normal[q] = normal[cp];
    const std::size_t i = in.pairs[q].i;
    double* f = in.acc_f + 3 * i;
    f[0] += force[3 * cp];
    f[1] += force[3 * cp + 1];
    f[2] += force[3 * cp + 2];
    if (torque) {
      double* t = in.acc_t + 3 * i;
      t[0] += ncf[3 * cp];
      t[1] += ncf[3 * cp + 1];
      t[2] += ncf[3 * cp + 2];
    }
  }
  return acc;
}

}  // namespace mgcd::dem::detail
