// The cross pairs of the forces stage, each computed by the piece of one of its ends from the
// cut's halo (halo.hpp). One pair at a time through contact_model.hpp's law steps: the pair
// kernel's lanes run the same operations (pair_forces.cpp), so a cross pair's force is the one
// the kernel would give it, on either side, bit for bit.
#include "halo.hpp"

#include "mgcd/dem/contact_model.hpp"

namespace mgcd::dem::detail {

namespace {

/// One end of a pair as the law reads it.
struct End {
  V3 x, v, w;
  double r, target;
};

[[gnu::always_inline]] inline End own_end(const PairInputs& in, std::size_t s) noexcept {
  return End{load(in.x, s), load(in.v, s), load(in.w, s), in.rad[s], in.target[s]};
}

[[gnu::always_inline]] inline End ghost_end(const GhostRecord& g) noexcept {
  return End{V3{g.x[0], g.x[1], g.x[2]}, V3{g.v[0], g.v[1], g.v[2]}, V3{g.w[0], g.w[1], g.w[2]},
             g.radius, g.target};
}

/// What a touching cross pair gives.
struct Response {
  V3 f, c;  ///< Force on i, n x F_t.
  double overlap, fn;
};

/// What the pair kernel does with one listed pair (test_one, then respond2's lane): the touching
/// test (a pair apart loses its history and its flag), the law, the history kept in h.
struct Law {
  const ContactLaw& law;
  double mu, grow_rate, lx, ly;
  bool history;  ///< The histories are read and written (friction, or some not yet +0.0).

  [[gnu::always_inline]] bool operator()(const End& a, const End& b, const Pair& pr, double eta,
                                         double* h, std::uint8_t& touched,
                                         Response& out) const noexcept {
    V3 d = a.x - b.x;
    d.x -= static_cast<double>(pr.shift[0]) * lx;
    d.y -= static_cast<double>(pr.shift[1]) * ly;
    V3 n;
    if (!law::normal(d, a.r + b.r, n, out.overlap)) {
      if (touched != 0) {  // the contact has opened
        h[0] = h[1] = h[2] = 0.0;
        touched = 0;
      }
      return false;
    }
    touched = 1;
    const V3 vc = law::contact_velocity(n, a.r, b.r, a.v, b.v, a.w, b.w);
    const double growth = grow_rate != 0.0 ? grow_rate * (a.target + b.target) : 0.0;
    V3 hv = history ? V3{h[0], h[1], h[2]} : V3{0.0, 0.0, 0.0};
    V3 ft;
    double cap, ft2;
    if (law::spring(law, n, out.overlap, vc, eta, mu, growth, hv, out.fn, ft, cap, ft2))
      law::coulomb_cap(cap, ft2, ft, hv);
    if (history) {
      h[0] = hv.x;
      h[1] = hv.y;
      h[2] = hv.z;
    }
    law::output(n, out.fn, ft, out.f, out.c);
    return true;
  }
};

Law law_of(const ContactLaw& c, double mu, double grow_rate, const PairInputs& in) noexcept {
  return Law{c, mu, grow_rate, in.lx, in.ly, mu != 0.0 || !in.history_zero};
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

[[gnu::always_inline]] inline double eta_of(const ContactLaw& c, const PairInputs& in,
                                            std::size_t q) noexcept {
  return c.damping == DampingModel::kLinearDashpot ? in.eta[q] : 0.0;
}

}  // namespace

void incoming_pairs(const ContactLaw& c, double mu, double grow_rate, const PairInputs& inputs,
                    const PieceLayout& layout, CutHalo& halo, std::size_t m) {
  const PairInputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  const Law step = law_of(c, mu, grow_rate, in);
  const bool torque = mu != 0.0;  // (else the torque sums stay +0.0: pair_forces.cpp)
  const GhostRecord* __restrict record = halo.record.data();
  double* __restrict hist = raw(halo.incoming_history);
  std::uint8_t* __restrict touched = halo.incoming_touched.data();
  const std::size_t k1 = layout.in_first[m + 1];
  for (std::size_t k = layout.in_first[m]; k < k1; ++k) {
    if (k + kAhead < k1) prefetch_record(record + halo.ghost_i[layout.incoming[k + kAhead]]);
    const std::uint32_t cp = layout.incoming[k];
    const std::size_t q = layout.cross[cp];
    const Pair pr = in.pairs[q];
    Response r;
    if (!step(ghost_end(record[halo.ghost_i[cp]]), own_end(in, pr.j), pr, eta_of(c, in, q),
              hist + 3 * k, touched[k], r))
      continue;
    double* f = in.acc_f + 3 * std::size_t{pr.j};
    f[0] -= r.f.x;
    f[1] -= r.f.y;
    f[2] -= r.f.z;
    if (torque) {
      double* t = in.acc_t + 3 * std::size_t{pr.j};
      t[0] += r.c.x;
      t[1] += r.c.y;
      t[2] += r.c.z;
    }
  }
}

ContactTally outgoing_pairs(const ContactLaw& c, double mu, double grow_rate,
                            const PairInputs& inputs, const PieceLayout& layout,
                            const CutHalo& halo, std::size_t m) {
  const PairInputs in = inputs;
  const Law step = law_of(c, mu, grow_rate, in);
  const bool torque = mu != 0.0;
  const GhostRecord* __restrict record = halo.record.data();
  ContactTally acc;
  const std::size_t c1 = layout.cross_first[m + 1];
  for (std::size_t cp = layout.cross_first[m]; cp < c1; ++cp) {
    if (cp + kAhead < c1) prefetch_record(record + halo.ghost_j[cp + kAhead]);
    const std::size_t q = layout.cross[cp];
    const Pair pr = in.pairs[q];
    const End a = own_end(in, pr.i), b = ghost_end(record[halo.ghost_j[cp]]);
    Response r;
    if (!step(a, b, pr, eta_of(c, in, q), in.hist + 3 * q, in.touched[q], r)) continue;
    in.normal[q] = r.fn;
    double* f = in.acc_f + 3 * std::size_t{pr.i};
    f[0] += r.f.x;
    f[1] += r.f.y;
    f[2] += r.f.z;
    if (torque) {
      double* t = in.acc_t + 3 * std::size_t{pr.i};
      t[0] += r.c.x;
      t[1] += r.c.y;
      t[2] += r.c.z;
    }
    // The overlap guard's scale: the smaller target radius (as the pair kernel).
    acc.add(r.overlap, b.target < a.target ? b.target : a.target, pr.i);
  }
  return acc;
}

}  // namespace mgcd::dem::detail
