// The pair kernel: each listed pair's force, two contacts at a time (lanes.hpp). Bitwise the
// same as chaining contact_model.hpp's law:: steps per pair (each lane runs the same IEEE
// operations in the same order), so the state does not depend on which lane, block or piece a
// pair falls in, nor on the thread count.
#include <algorithm>
#include <cstring>

#include "forces.hpp"
#include "lanes.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

PairInputs PairInputs::of(const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                          PairForces& pf) noexcept {
  return PairInputs{raw(p.position),
                    raw(p.velocity),
                    raw(p.omega),
                    p.radius.data(),
                    p.target_radius.data(),
                    pf.eta.data(),
                    nb.pairs.data(),
                    raw(nb.history),
                    pf.normal_force.data(),
                    raw(pf.force),
                    raw(pf.n_cross_ft),
                    raw(pf.sum_force),
                    raw(pf.sum_ncf),
                    pf.touched.data(),
                    box.lx,
                    box.ly,
                    pf.history_zero};
}

namespace {

constexpr std::size_t kPairGrain = 4096;  // pairs per parallel piece of the reference pass
constexpr std::size_t kBlock = 128;       // pairs per block of the two passes

/// One block of pairs, by slot s (the pair's place in the block): branch vector, squared
/// distance and radius sum; then the slots of the pairs that touch (one spare: an odd count is
/// padded with a copy of the last).
struct Block {
  alignas(16) double dx[kBlock], dy[kBlock], dz[kBlock], d2[kBlock], sum[kBlock];
  std::uint32_t touching[kBlock + 1];
};

/// Slot s of a block starting at pair `base` is pair base + s (a run of the list).
struct Run {
  std::size_t base;
  [[gnu::always_inline]] std::size_t operator()(std::size_t s) const noexcept { return base + s; }
};
/// Where pass 2 puts a touching pair's force besides its normal force.
enum class Out {
  kScatter,  ///< Straight into both particles' sums (a piece's interior pairs).
  kStored,   ///< Into the per-pair arrays (the reference path).
};

/// The touching test of pair q into slot s (law::normal's); false when apart. Pairs apart lose
/// their history (the contact has opened) and their touched flag; a pair whose flag is 0 has a
/// zero history already, so a pair apart only costs a store when it touched before. Its force
/// is left as it was (the sums only read the pairs whose flag is set).
[[gnu::always_inline]] inline bool test_one(const PairInputs& in, std::size_t q, std::size_t s,
                                            Block& t) noexcept {
  const Pair pr = in.pairs[q];
  V3 d = load(in.x, pr.i) - load(in.x, pr.j);
  d.x -= static_cast<double>(pr.shift[0]) * in.lx;  // shift 0 subtracts +0.0: no change
  d.y -= static_cast<double>(pr.shift[1]) * in.ly;
  const double d2 = dot(d, d), sum = in.rad[pr.i] + in.rad[pr.j];
  if (d2 < sum * sum) {
    t.dx[s] = d.x;
    t.dy[s] = d.y;
    t.dz[s] = d.z;
    t.d2[s] = d2;
    t.sum[s] = sum;
    in.touched[q] = 1;
    return true;
  }
  if (in.touched[q]) {  // the contact has opened
    store(in.hist, q, V3{0.0, 0.0, 0.0});
    in.touched[q] = 0;
  }
  return false;
}

/// Pass 1 where few pairs touch (a gas), pairs [b0, b1): one pair at a time, a branch on the
/// touching test (predictable then). kCross: the pairs with j >= end_j are skipped whole.
template <bool kCross>
std::size_t select_sparse(const PairInputs& inputs, std::size_t b0, std::size_t b1,
                          std::uint32_t end_j, Block& t) {
  const PairInputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  std::size_t nt = 0;
  for (std::size_t q = b0; q < b1; ++q) {
    if constexpr (kCross)
      if (in.pairs[q].j >= end_j) continue;
    if (test_one(in, q, q - b0, t)) t.touching[nt++] = static_cast<std::uint32_t>(q - b0);
  }
  if (nt % 2 == 1) t.touching[nt] = t.touching[nt - 1];
  return nt;
}

/// A lane mask from two conditions.
[[gnu::always_inline]] inline M2 mask2(bool a, bool b) noexcept {
  return M2{-static_cast<std::int64_t>(a), -static_cast<std::int64_t>(b)};
}

/// Pass 1 where many touch (a bed), pairs [b0, b1): two at a time, branch free (about every
/// other listed pair touches: a branch on it would be mispredicted that often). kStored (the
/// reference pass): every pair's force is zeroed (pass 2 writes those that touch), so the
/// gather reads every pair without a branch. kCross: the pairs with j >= end_j (cross pairs,
/// done on their own) keep their history and flag and are not selected. !kHist: every history is
/// +0.0 and stays so (no friction, PairForces::history_zero), so none is read or written.
template <bool kStored, bool kCross, bool kHist>
std::size_t select_dense(const PairInputs& inputs, std::size_t b0, std::size_t b1,
                         std::uint32_t end_j, Block& t) {
  const PairInputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  std::size_t nt = 0, s = 0;
  const std::size_t n = b1 - b0;
  for (; s + 2 <= n; s += 2) {
    const std::size_t q = b0 + s;
    const Pair p0 = in.pairs[q], p1 = in.pairs[q + 1];
    // A cross pair's other end belongs to another piece: its lanes are discarded below, so they
    // read i's data in place of j's, and never a line that another core writes.
    std::uint32_t j0 = p0.j, j1 = p1.j;
    if constexpr (kCross) {
      j0 = j0 >= end_j ? p0.i : j0;
      j1 = j1 >= end_j ? p1.i : j1;
    }
    W3 d = gather3(in.x, p0.i, p1.i) - gather3(in.x, j0, j1);
    std::uint16_t sh0, sh1;  // shift x, y of each pair, tested at once
    std::memcpy(&sh0, p0.shift.data(), sizeof sh0);
    std::memcpy(&sh1, p1.shift.data(), sizeof sh1);
    if ((sh0 | sh1) != 0) {
      // A lane with shift 0 subtracts +0.0, which leaves every double as it is.
      d.x -= D2{static_cast<double>(p0.shift[0]), static_cast<double>(p1.shift[0])} * splat(in.lx);
      d.y -= D2{static_cast<double>(p0.shift[1]), static_cast<double>(p1.shift[1])} * splat(in.ly);
    }
    const D2 d2 = dot(d, d);
    const D2 sum = D2{in.rad[p0.i], in.rad[p1.i]} + D2{in.rad[j0], in.rad[j1]};
    M2 touch = d2 < sum * sum;
    M2 keep_h = touch;
    std::uint8_t flag0, flag1;
    if constexpr (kCross) {
      const bool c0 = p0.j >= end_j, c1 = p1.j >= end_j;
      const M2 cross = mask2(c0, c1);
      keep_h = touch | cross;
      touch = touch & ~cross;
      const unsigned tb = bits(touch);
      flag0 = c0 ? in.touched[q] : static_cast<std::uint8_t>(tb & 1u);
      flag1 = c1 ? in.touched[q + 1] : static_cast<std::uint8_t>(tb >> 1);
    } else {
      const unsigned tb = bits(touch);
      flag0 = static_cast<std::uint8_t>(tb & 1u);
      flag1 = static_cast<std::uint8_t>(tb >> 1);
    }
    const unsigned tb = bits(touch);
    store2(t.dx + s, d.x);
    store2(t.dy + s, d.y);
    store2(t.dz + s, d.z);
    store2(t.d2 + s, d2);
    store2(t.sum + s, sum);
    t.touching[nt] = static_cast<std::uint32_t>(s);
    nt += tb & 1u;
    t.touching[nt] = static_cast<std::uint32_t>(s + 1);
    nt += tb >> 1;
    // The two pairs' histories are 6 packed doubles: (x0 y0) (z0 x1) (y1 z1).
    if constexpr (kHist) {
      double* h = in.hist + 3 * q;
      store2(h, keep(load2(h), __builtin_shufflevector(keep_h, keep_h, 0, 0)));
      store2(h + 2, keep(load2(h + 2), keep_h));
      store2(h + 4, keep(load2(h + 4), __builtin_shufflevector(keep_h, keep_h, 1, 1)));
    } else {
      (void)keep_h;
    }
    in.touched[q] = flag0;
    in.touched[q + 1] = flag1;
    if constexpr (kStored) {
      double* f = in.force + 3 * q;
      double* c = in.ncf + 3 * q;
      for (int k = 0; k < 6; k += 2) {
        store2(f + k, splat(0.0));
        store2(c + k, splat(0.0));
      }
    }
  }
  if (s < n) {  // an odd block (the end of a run): its last pair alone
    const std::size_t q = b0 + s;
    if (kCross && in.pairs[q].j >= end_j) {
      // a cross pair: done on its own (halo.hpp)
    } else if (test_one(in, q, s, t)) {
      t.touching[nt++] = static_cast<std::uint32_t>(s);
    } else if constexpr (kStored) {
      store(in.force, q, V3{0.0, 0.0, 0.0});
      store(in.ncf, q, V3{0.0, 0.0, 0.0});
    }
  }
  if (nt % 2 == 1) t.touching[nt] = t.touching[nt - 1];
  return nt;
}

/// The scatter: pair (i, j)'s lane `l` force f and n x F_t c added to the particles' sums, j's
/// first (F_j -= f, then F_i += f): each particle gets its pairs in increasing partner order
/// when the pairs of a piece come in pair order (pieces.hpp). !kTorque (no friction): c is a
/// vector of signed zeros, and a sum that starts at +0.0 stays +0.0 whatever signed zeros are
/// added to it, so the torque sums are left alone (the same bits, two cache lines fewer).
template <bool kTorque>
[[gnu::always_inline]] inline void add_to_sums(const PairInputs& in, std::uint32_t i,
                                               std::uint32_t j, const W3& f, const W3& c,
                                               int l) noexcept {
  double* fi = in.acc_f + 3 * std::size_t{i};
  double* fj = in.acc_f + 3 * std::size_t{j};
  double* ti = in.acc_t + 3 * std::size_t{i};
  double* tj = in.acc_t + 3 * std::size_t{j};
  const double fx = f.x[l], fy = f.y[l], fz = f.z[l];
  const double cx = c.x[l], cy = c.y[l], cz = c.z[l];
  fj[0] -= fx;
  fj[1] -= fy;
  fj[2] -= fz;
  if constexpr (kTorque) {
    tj[0] += cx;
    tj[1] += cy;
    tj[2] += cz;
  }
  fi[0] += fx;
  fi[1] += fy;
  fi[2] += fz;
  if constexpr (kTorque) {
    ti[0] += cx;
    ti[1] += cy;
    ti[2] += cz;
  }
}

/// Pass 2: law::normal (from the branch vector), contact_velocity, spring, coulomb_cap and
/// output (as kOut says) for the touching pairs s and s + 1 of the block (pairs idx(slot)),
/// then the tally. !kHist: the histories are all +0.0 and stay so (no friction): none is written.
template <bool kDashpot, bool kFriction, bool kHist, Out kOut, class Index>
[[gnu::always_inline]] inline void respond2(const ContactLaw& c, double mu, double grow_rate,
                                            const PairInputs& in, const Block& t, Index idx,
                                            std::size_t s, bool second, ContactTally& acc) {
  // (Called with a local copy of the inputs: its stores cannot alias the pointers.)
  const std::uint32_t s0 = t.touching[s], s1 = t.touching[s + 1];
  const D2 dist = sqrt2(D2{t.d2[s0], t.d2[s1]});
  const D2 inv = splat(1.0) / dist;
  const M2 has_normal = dist > splat(0.0);  // coincident centres: the fixed normal +z
  const W3 n{select(has_normal, inv * D2{t.dx[s0], t.dx[s1]}, splat(0.0)),
             select(has_normal, inv * D2{t.dy[s0], t.dy[s1]}, splat(0.0)),
             select(has_normal, inv * D2{t.dz[s0], t.dz[s1]}, splat(1.0))};
  const D2 overlap = D2{t.sum[s0], t.sum[s1]} - dist;

  const std::uint32_t q0 = static_cast<std::uint32_t>(idx(s0));
  const std::uint32_t q1 = static_cast<std::uint32_t>(idx(s1));
  const std::uint32_t i0 = in.pairs[q0].i, i1 = in.pairs[q1].i;
  const std::uint32_t j0 = in.pairs[q0].j, j1 = in.pairs[q1].j;
  const D2 ri{in.rad[i0], in.rad[i1]}, rj{in.rad[j0], in.rad[j1]};
  const W3 wi = gather3(in.w, i0, i1), wj = gather3(in.w, j0, j1);
  const W3 vc = (gather3(in.v, i0, i1) - gather3(in.v, j0, j1)) - cross(ri * wi + rj * wj, n);

  // law::spring
  const D2 vn = dot(vc, n);
  D2 vsep = vn;
  if (grow_rate != 0.0) {
    const D2 growth =
        splat(grow_rate) * D2{in.target[i0] + in.target[j0], in.target[i1] + in.target[j1]};
    vsep = vn - growth;
  } else {
    vsep = vn - splat(0.0);
  }
  const D2 spring = splat(c.k_n) * overlap;
  D2 fn;
  if constexpr (kDashpot) {
    fn = spring - D2{in.eta[q0], in.eta[q1]} * vsep;
  } else {
    const D2 sgn =
        select(vsep > splat(0.0), splat(1.0), select(vsep < splat(0.0), splat(-1.0), splat(0.0)));
    fn = spring * (splat(1.0) - splat(c.gamma_n) * sgn);
  }
  W3 h{splat(0.0), splat(0.0), splat(0.0)}, ft = h;
  if constexpr (kFriction) {
    const W3 vs = vc - vn * n;
    h = gather3(in.hist, q0, q1);
    h = h - dot(h, n) * n;
    h = h + splat(c.dt) * vs;
    ft = splat(-c.k_s) * h;
    const D2 cap = splat(mu) * abs2(fn);
    const D2 ft2 = dot(ft, ft);
    const M2 sliding = ft2 > cap * cap;
    if (any(sliding)) {  // law::coulomb_cap (a lane that does not slide keeps its spring)
      const D2 scale = cap / sqrt2(ft2);
      ft = select(sliding, scale * ft, ft);
      h = select(sliding, scale * h, h);
    }
  }
  // law::output
  const W3 f{fn * n.x + ft.x, fn * n.y + ft.y, fn * n.z + ft.z};
  const W3 ncf = cross(n, ft);
  in.normal[q0] = fn[0];
  in.normal[q1] = fn[1];  // (q1 == q0 with equal lanes when there is no second pair)
  if constexpr (kOut == Out::kScatter) {
    add_to_sums<kFriction>(in, i0, j0, f, ncf, 0);
    if (second) add_to_sums<kFriction>(in, i1, j1, f, ncf, 1);
  } else {
    scatter3(in.force, q0, q1, f);
    scatter3(in.ncf, q0, q1, ncf);
  }
  if constexpr (kHist) scatter3(in.hist, q0, q1, h);

  // The overlap guard's scale: the smaller target radius.
  const D2 ti{in.target[i0], in.target[i1]}, tj{in.target[j0], in.target[j1]};
  const D2 r_min = select(tj < ti, tj, ti);
  acc.add(overlap[0], r_min[0], i0);
  if (second) acc.add(overlap[1], r_min[1], i1);
}

/// Calls f.template operator()<kDashpot, kFriction, kHist>() for the law at hand. Without
/// friction every pass writes +0.0 to each history it touches (law::spring: mu = 0 zeroes the
/// tangential spring), so once all are +0.0 (history_zero) the histories need no traffic at all:
/// kHist = false then, the same bits.
template <class F>
decltype(auto) with_law(const ContactLaw& c, double mu, bool history_zero, F&& f) {
  const bool dashpot = c.damping == DampingModel::kLinearDashpot;
  const bool friction = mu != 0.0;
  if (dashpot) {
    if (friction) return f.template operator()<true, true, true>();
    return history_zero ? f.template operator()<true, false, false>()
                        : f.template operator()<true, false, true>();
  }
  if (friction) return f.template operator()<false, true, true>();
  return history_zero ? f.template operator()<false, false, false>()
                      : f.template operator()<false, false, true>();
}

template <bool kDashpot, bool kFriction, bool kHist, bool kCross>
ContactTally run_owned(const ContactLaw& c, double mu, double grow_rate, const PairInputs& inputs,
                       std::size_t b, std::size_t e, std::uint32_t end_j, bool sparse) {
  Block t;
  const PairInputs in = inputs;  // a local copy: the kernel's stores cannot alias its pointers
  ContactTally acc;
  for (std::size_t b0 = b; b0 < e; b0 += kBlock) {
    const std::size_t b1 = std::min(e, b0 + kBlock);
    const std::size_t nt = sparse ? select_sparse<kCross>(in, b0, b1, end_j, t)
                                  : select_dense<false, kCross, kHist>(in, b0, b1, end_j, t);
    for (std::size_t s = 0; s < nt; s += 2)
      respond2<kDashpot, kFriction, kHist, Out::kScatter>(c, mu, grow_rate, in, t, Run{b0}, s,
                                                          s + 1 < nt, acc);
  }
  return acc;
}

}  // namespace

ContactTally pairs_owned(const ContactLaw& c, double mu, double grow_rate, const PairInputs& in,
                         std::size_t b, std::size_t e, std::uint32_t end_j, bool sparse) {
  // A piece that ends at the last particle has no cross pairs: the plain loop.
  const bool cross = end_j != kNoCross;
  return with_law(c, mu, in.history_zero, [&]<bool kDashpot, bool kFriction, bool kHist>() {
    return cross ? run_owned<kDashpot, kFriction, kHist, true>(c, mu, grow_rate, in, b, e, end_j,
                                                               sparse)
                 : run_owned<kDashpot, kFriction, kHist, false>(c, mu, grow_rate, in, b, e, end_j,
                                                                sparse);
  });
}

ContactTally pairs_stored(const ContactLaw& c, double mu, double grow_rate, const PairInputs& in,
                          std::size_t b, std::size_t e) {
  return with_law(c, mu, in.history_zero, [&]<bool kDashpot, bool kFriction, bool kHist>() {
    Block t;
    const PairInputs local = in;  // (as run_owned)
    ContactTally acc;
    for (std::size_t b0 = b; b0 < e; b0 += kBlock) {
      const std::size_t b1 = std::min(e, b0 + kBlock);
      const std::size_t nt = select_dense<true, false, kHist>(local, b0, b1, 0, t);
      for (std::size_t s = 0; s < nt; s += 2)
        respond2<kDashpot, kFriction, kHist, Out::kStored>(c, mu, grow_rate, local, t, Run{b0}, s,
                                                           s + 1 < nt, acc);
    }
    return acc;
  });
}

void count_touching(const PairInputs& inputs, const PieceLayout& layout,
                    const std::vector<std::uint32_t>& i_start, std::vector<std::uint32_t>& out) {
  const std::size_t leaves = layout.leaf.size() - 1;
  out.resize(leaves);
  par::parallel_for(0, leaves, 16, [&](std::size_t l0, std::size_t l1) {
    const PairInputs in = inputs;
    for (std::size_t l = l0; l < l1; ++l) {
      std::uint32_t c = 0;
      for (std::size_t q = i_start[layout.leaf[l]]; q < i_start[layout.leaf[l + 1]]; ++q) {
        const Pair pr = in.pairs[q];
        V3 d = load(in.x, pr.i) - load(in.x, pr.j);
        d.x -= static_cast<double>(pr.shift[0]) * in.lx;
        d.y -= static_cast<double>(pr.shift[1]) * in.ly;
        const double sum = in.rad[pr.i] + in.rad[pr.j];
        c += dot(d, d) < sum * sum ? 1u : 0u;
      }
      out[l] = c;
    }
  });
}

ContactTally compute_pair_forces(const ContactLaw& c, double mu, double grow_rate,
                                 const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                                 bool sparse, PairForces& out) {
  const PairInputs in = PairInputs::of(p, box, nb, out);
  out.check_touched = sparse;
  return with_law(c, mu, in.history_zero, [&]<bool kDashpot, bool kFriction, bool kHist>() {
    auto body = [&](std::size_t b, std::size_t e, ContactTally acc) {
      Block t;
      const PairInputs local = in;
      for (std::size_t b0 = b; b0 < e; b0 += kBlock) {
        const std::size_t b1 = std::min(e, b0 + kBlock);
        const std::size_t nt = sparse ? select_sparse<false>(local, b0, b1, 0, t)
                                      : select_dense<true, false, kHist>(local, b0, b1, 0, t);
        for (std::size_t s = 0; s < nt; s += 2)
          respond2<kDashpot, kFriction, kHist, Out::kStored>(c, mu, grow_rate, local, t, Run{b0}, s,
                                                             s + 1 < nt, acc);
      }
      return acc;
    };
    return par::reduce(std::size_t{0}, nb.pairs.size(), kPairGrain, ContactTally{}, body,
                       ContactTally::join);
  });
}

}  // namespace mgcd::dem::detail
