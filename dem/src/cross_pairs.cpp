// The cross pairs of the forces stage, each computed by the piece of one of its ends from the
// cut's halo (halo.hpp). One pair at a time through contact_model.hpp's pair_contact: the pair
// kernel's lanes run the same operations (pair_forces.cpp), so a cross pair's force is the one
// the kernel would give it, on either side, bit for bit.
#include "halo.hpp"

#include "mgcd/dem/contact_model.hpp"

namespace mgcd::dem::detail {

namespace {

/// One end of a pair as the law reads it.
struct End {
  Vec3d x, v, w;
  double r, target;
};

[[gnu::always_inline]] inline End own_end(const PairInputs& in, std::size_t s) noexcept {
  const auto at = [s](const double* a) { return Vec3d(a[3 * s], a[3 * s + 1], a[3 * s + 2]); };
  return End{at(in.x), at(in.v), at(in.w), in.rad[s], in.target[s]};
}

[[gnu::always_inline]] inline End ghost_end(const GhostRecord& g) noexcept {
  return End{Vec3d(g.x[0], g.x[1], g.x[2]), Vec3d(g.v[0], g.v[1], g.v[2]),
             Vec3d(g.w[0], g.w[1], g.w[2]), g.radius, g.target};
}

/// pair_contact for pair `pr` with ends a (its i) and b (its j), as the pair kernel runs it: the
/// branch vector with the pair's periodic shift, the growth of the two radii, the pair's dashpot
/// coefficient; its history h (zeroed when the contact has opened) and flag updated.
[[gnu::always_inline]] inline bool touch(const ContactLaw& law, double mu, double grow_rate,
                                         const PairInputs& in, const End& a, const End& b,
                                         const Pair& pr, std::size_t q, Vec3d& h,
                                         std::uint8_t& touched, ContactForce& out) noexcept {
  Vec3d d = a.x - b.x;
  d.x() -= static_cast<double>(pr.shift[0]) * in.lx;
  d.y() -= static_cast<double>(pr.shift[1]) * in.ly;
  const double growth = grow_rate != 0.0 ? grow_rate * (a.target + b.target) : 0.0;
  const double eta = law.damping == DampingModel::kLinearDashpot ? in.eta[q] : 0.0;
  const bool on = pair_contact(law, d, a.r, b.r, a.v, b.v, a.w, b.w, eta, mu, growth, h, out);
  touched = on ? 1 : 0;
  return on;
}

// Pairs ahead whose far record is asked for: a record was written by another core since this
// one last read it (a round trip of a few hundred ns here), and the outgoing pairs reach their
// far ends in no order the hardware prefetcher follows.
constexpr std::size_t kAhead = 16;

[[gnu::always_inline]] inline void prefetch_record(const GhostRecord* r) noexcept {
  const char* c = reinterpret_cast<const char*>(r);
  __builtin_prefetch(c);
  __builtin_prefetch(c + sizeof(GhostRecord) - 1);
}

}  // namespace

void incoming_pairs(const ContactLaw& c, double mu, double grow_rate, const PairInputs& inputs,
                    const PieceLayout& layout, CutHalo& halo, std::size_t m) {
  const PairInputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  const bool torque = mu != 0.0;  // (else the torque sums stay +0.0: pair_forces.cpp)
  const GhostRecord* __restrict record = halo.record.data();
  const std::size_t k1 = layout.in_first[m + 1];
  for (std::size_t k = layout.in_first[m]; k < k1; ++k) {
    if (k + kAhead < k1) prefetch_record(record + halo.ghost_i[layout.incoming[k + kAhead]]);
    const std::uint32_t cp = layout.incoming[k];
    const std::size_t q = layout.cross[cp];
    const Pair pr = in.pairs[q];
    ContactForce r;
    if (!touch(c, mu, grow_rate, in, ghost_end(record[halo.ghost_i[cp]]), own_end(in, pr.j), pr,
               q, halo.incoming_history[k], halo.incoming_touched[k], r))
      continue;
    double* f = in.acc_f + 3 * std::size_t{pr.j};
    f[0] -= r.force.x();
    f[1] -= r.force.y();
    f[2] -= r.force.z();
    if (torque) {
      double* t = in.acc_t + 3 * std::size_t{pr.j};
      t[0] += r.n_cross_ft.x();
      t[1] += r.n_cross_ft.y();
      t[2] += r.n_cross_ft.z();
    }
  }
}

ContactTally outgoing_pairs(const ContactLaw& c, double mu, double grow_rate,
                            const PairInputs& inputs, const PieceLayout& layout,
                            const CutHalo& halo, std::size_t m) {
  const PairInputs in = inputs;
  const bool torque = mu != 0.0;
  const GhostRecord* __restrict record = halo.record.data();
  Vec3d* history = reinterpret_cast<Vec3d*>(in.hist);  // (the list's histories, as raw() made it)
  ContactTally acc;
  const std::size_t c1 = layout.cross_first[m + 1];
  for (std::size_t cp = layout.cross_first[m]; cp < c1; ++cp) {
    if (cp + kAhead < c1) prefetch_record(record + halo.ghost_j[cp + kAhead]);
    const std::size_t q = layout.cross[cp];
    const Pair pr = in.pairs[q];
    const End a = own_end(in, pr.i), b = ghost_end(record[halo.ghost_j[cp]]);
    ContactForce r;
    if (!touch(c, mu, grow_rate, in, a, b, pr, q, history[q], in.touched[q], r)) continue;
    in.normal[q] = r.normal_force;
    double* f = in.acc_f + 3 * std::size_t{pr.i};
    f[0] += r.force.x();
    f[1] += r.force.y();
    f[2] += r.force.z();
    if (torque) {
      double* t = in.acc_t + 3 * std::size_t{pr.i};
      t[0] += r.n_cross_ft.x();
      t[1] += r.n_cross_ft.y();
      t[2] += r.n_cross_ft.z();
    }
    // The overlap guard's scale: the smaller target radius (as the pair kernel).
    acc.add(r.overlap, b.target < a.target ? b.target : a.target, pr.i);
  }
  return acc;
}

}  // namespace mgcd::dem::detail
