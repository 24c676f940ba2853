// The forces stage: every listed pair's force, two contacts at a time (lanes.hpp). Bitwise the
// same as chaining contact_model.hpp's law:: steps per pair (each lane runs the same IEEE
// operations in the same order), so the state does not depend on which lane or block a pair
// falls in, nor on the thread count.
#include <algorithm>
#include <cstring>

#include "forces.hpp"
#include "lanes.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {

constexpr std::size_t kPairGrain = 4096;  // pairs per parallel piece (fixed: deterministic tally)
constexpr std::size_t kBlock = 128;       // pairs per block of the two passes

/// One block of listed pairs, by slot s = q - (block start): branch vector, squared distance and
/// radius sum; then the slots of the pairs that touch (one spare: an odd count is padded with a
/// copy of the last).
struct Block {
  alignas(16) double dx[kBlock], dy[kBlock], dz[kBlock], d2[kBlock], sum[kBlock];
  std::uint32_t touching[kBlock + 1];
};

struct Inputs {
  const double* __restrict x;
  const double* __restrict v;
  const double* __restrict w;
  const double* __restrict rad;
  const double* __restrict target;
  const double* __restrict eta;
  const double* __restrict rmin;
  const Pair* __restrict pairs;
  double* __restrict hist;
  double* __restrict force;
  double* __restrict ncf;
  double* __restrict acc_f;          ///< Scatter mode: per-particle force sums (else null).
  double* __restrict acc_t;          ///< Scatter mode: per-particle n x F_t sums (else null).
  std::uint8_t* __restrict touched;  ///< 1 where the pair touched at the last evaluation.
  double lx, ly;
};

/// Pass 1 over pairs [b0, b1): the touching test (law::normal's). Pairs apart lose their history
/// (the contact has opened) and their touched flag; the flags are kept up to date in every mode
/// (PairForces::touched). Returns the number of touching pairs.
///
/// Where few pairs touch (a gas): one pair at a time with a branch on the touching test, which is
/// then predictable; a pair apart only costs a store when it touched before (a pair whose flag
/// is 0 has a zero history already), and its force is left as it was: the gather checks the
/// flags after this pass (kScatter: the forces go straight into the particles' sums).
std::size_t select_touching_sparse(const Inputs& inputs, std::size_t b0, std::size_t b1, Block& t) {
  const Inputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  std::size_t nt = 0;
  for (std::size_t q = b0; q < b1; ++q) {
    const Pair pr = in.pairs[q];
    V3 d = load(in.x, pr.i) - load(in.x, pr.j);
    d.x -= static_cast<double>(pr.shift[0]) * in.lx;  // shift 0 subtracts +0.0: no change
    d.y -= static_cast<double>(pr.shift[1]) * in.ly;
    const double d2 = dot(d, d), sum = in.rad[pr.i] + in.rad[pr.j];
    if (d2 < sum * sum) {
      const std::size_t s = q - b0;
      t.dx[s] = d.x;
      t.dy[s] = d.y;
      t.dz[s] = d.z;
      t.d2[s] = d2;
      t.sum[s] = sum;
      t.touching[nt++] = static_cast<std::uint32_t>(s);
      in.touched[q] = 1;
    } else if (in.touched[q]) {  // the contact has opened
      store(in.hist, q, V3{0.0, 0.0, 0.0});
      in.touched[q] = 0;
    }
  }
  if (nt % 2 == 1) t.touching[nt] = t.touching[nt - 1];
  return nt;
}

/// Where many touch (a bed): two at a time, branch free (about every other listed pair touches:
/// a branch on it would be mispredicted that often); outside scatter mode every pair's force is
/// zeroed (pass 2 writes those that touch), so the gather reads every pair without a branch.
template <bool kScatter>
std::size_t select_touching(const Inputs& inputs, std::size_t b0, std::size_t b1, Block& t) {
  const Inputs in = inputs;  // a local copy: the stores below cannot alias its pointers
  std::size_t nt = 0, s = 0;
  const std::size_t n = b1 - b0;
  for (; s + 2 <= n; s += 2) {
    const std::size_t q = b0 + s;
    const Pair p0 = in.pairs[q], p1 = in.pairs[q + 1];
    W3 d = gather3(in.x, p0.i, p1.i) - gather3(in.x, p0.j, p1.j);
    std::uint16_t sh0, sh1;  // shift x, y of each pair, tested at once
    std::memcpy(&sh0, p0.shift.data(), sizeof sh0);
    std::memcpy(&sh1, p1.shift.data(), sizeof sh1);
    if ((sh0 | sh1) != 0) {
      // A lane with shift 0 subtracts +0.0, which leaves every double as it is.
      d.x -= D2{static_cast<double>(p0.shift[0]), static_cast<double>(p1.shift[0])} * splat(in.lx);
      d.y -= D2{static_cast<double>(p0.shift[1]), static_cast<double>(p1.shift[1])} * splat(in.ly);
    }
    const D2 d2 = dot(d, d);
    const D2 sum = D2{in.rad[p0.i], in.rad[p1.i]} + D2{in.rad[p0.j], in.rad[p1.j]};
    const M2 touch = d2 < sum * sum;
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
    double* h = in.hist + 3 * q;
    store2(h, keep(load2(h), __builtin_shufflevector(touch, touch, 0, 0)));
    store2(h + 2, keep(load2(h + 2), touch));
    store2(h + 4, keep(load2(h + 4), __builtin_shufflevector(touch, touch, 1, 1)));
    in.touched[q] = static_cast<std::uint8_t>(tb & 1u);
    in.touched[q + 1] = static_cast<std::uint8_t>(tb >> 1);
    if constexpr (!kScatter) {
      double* f = in.force + 3 * q;
      double* c = in.ncf + 3 * q;
      for (int k = 0; k < 6; k += 2) {
        store2(f + k, splat(0.0));
        store2(c + k, splat(0.0));
      }
    }
  }
  if (s < n) {  // an odd block (the end of the list): its last pair alone
    const std::size_t q = b0 + s;
    const Pair pr = in.pairs[q];
    V3 d = load(in.x, pr.i) - load(in.x, pr.j);
    d.x -= static_cast<double>(pr.shift[0]) * in.lx;
    d.y -= static_cast<double>(pr.shift[1]) * in.ly;
    const double d2 = dot(d, d), sum = in.rad[pr.i] + in.rad[pr.j];
    const bool touch = d2 < sum * sum;
    t.dx[s] = d.x;
    t.dy[s] = d.y;
    t.dz[s] = d.z;
    t.d2[s] = d2;
    t.sum[s] = sum;
    t.touching[nt] = static_cast<std::uint32_t>(s);
    nt += touch ? 1 : 0;
    const V3 zero{0.0, 0.0, 0.0};
    if (!touch) store(in.hist, q, zero);
    in.touched[q] = touch ? 1 : 0;
    if constexpr (!kScatter) {
      store(in.force, q, zero);
      store(in.ncf, q, zero);
    }
  }
  if (nt % 2 == 1) t.touching[nt] = t.touching[nt - 1];
  return nt;
}

/// Pass 2: law::normal (from the branch vector), contact_velocity, spring, coulomb_cap and
/// output for touching pairs s and s + 1 of the block, then the tally (in pair order).
/// Scatter mode: pair (i, j)'s lane `l` force f and n x F_t c added to the particles' sums,
/// j's first (F_j -= f, then F_i += f): the gather's per-particle order (see run_pairs).
[[gnu::always_inline]] inline void add_to_sums(const Inputs& in, std::uint32_t i, std::uint32_t j,
                                               const W3& f, const W3& c, int l) noexcept {
  double* fi = in.acc_f + 3 * std::size_t{i};
  double* fj = in.acc_f + 3 * std::size_t{j};
  double* ti = in.acc_t + 3 * std::size_t{i};
  double* tj = in.acc_t + 3 * std::size_t{j};
  const double fx = f.x[l], fy = f.y[l], fz = f.z[l];
  const double cx = c.x[l], cy = c.y[l], cz = c.z[l];
  fj[0] -= fx;
  fj[1] -= fy;
  fj[2] -= fz;
  tj[0] += cx;
  tj[1] += cy;
  tj[2] += cz;
  fi[0] += fx;
  fi[1] += fy;
  fi[2] += fz;
  ti[0] += cx;
  ti[1] += cy;
  ti[2] += cz;
}

template <bool kDashpot, bool kFriction, bool kScatter>
[[gnu::always_inline]] inline void respond2(const ContactLaw& c, double mu, double grow_rate,
                                            const Inputs& in, const Block& t, std::size_t b0,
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

  const std::uint32_t q0 = static_cast<std::uint32_t>(b0 + s0);
  const std::uint32_t q1 = static_cast<std::uint32_t>(b0 + s1);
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
  scatter3(in.force, q0, q1, f);
  if constexpr (kScatter) {
    add_to_sums(in, i0, j0, f, ncf, 0);
    if (second) add_to_sums(in, i1, j1, f, ncf, 1);
  } else {
    scatter3(in.ncf, q0, q1, ncf);
  }
  scatter3(in.hist, q0, q1, h);

  const D2 energy = splat(0.5 * c.k_n) * overlap * overlap + splat(0.5 * c.k_s) * dot(h, h);
  acc.add(overlap[0], in.rmin[q0], energy[0], i0);
  if (second) acc.add(overlap[1], in.rmin[q1], energy[1], i1);
}

/// Scatter mode runs the pieces in order on one thread: the pairs are sorted by (i, j) with
/// i < j, so particle k receives the pairs where it is j (all with i < k) before those where it
/// is i, each in pair order -- the order in which the gather sums them through the incidence.
/// The pairs apart add nothing there, where the gather adds their +0.0: a sum that starts at
/// +0.0 never becomes -0.0 under additions, and x + 0.0 = x for every other x, so the sums are
/// bitwise the gather's.
template <bool kDashpot, bool kFriction, bool kScatter>
ContactTally run_pairs(const ContactLaw& c, double mu, double grow_rate, const Inputs& inputs,
                       std::size_t np, bool sparse) {
  auto body = [&](std::size_t b, std::size_t e, ContactTally acc) {
    Block t;
    const Inputs in = inputs;  // a local copy: the kernel's stores cannot alias its pointers
    for (std::size_t b0 = b; b0 < e; b0 += kBlock) {
      const std::size_t b1 = std::min(e, b0 + kBlock);
      const std::size_t nt =
          sparse ? select_touching_sparse(in, b0, b1, t) : select_touching<kScatter>(in, b0, b1, t);
      for (std::size_t s = 0; s < nt; s += 2)
        respond2<kDashpot, kFriction, kScatter>(c, mu, grow_rate, in, t, b0, s, s + 1 < nt, acc);
    }
    return acc;
  };
  if constexpr (kScatter)
    return par::reduce_in_order(std::size_t{0}, np, kPairGrain, ContactTally{}, body,
                                ContactTally::join);
  else
    return par::reduce(std::size_t{0}, np, kPairGrain, ContactTally{}, body, ContactTally::join);
}

template <bool kScatter>
ContactTally run_law(const ContactLaw& c, double mu, double grow_rate, const Inputs& in,
                     std::size_t np, bool sparse) {
  const bool dashpot = c.damping == DampingModel::kLinearDashpot;
  const bool friction = mu != 0.0;  // law::spring: mu = 0 zeroes the tangential spring
  if (dashpot)
    return friction ? run_pairs<true, true, kScatter>(c, mu, grow_rate, in, np, sparse)
                    : run_pairs<true, false, kScatter>(c, mu, grow_rate, in, np, sparse);
  return friction ? run_pairs<false, true, kScatter>(c, mu, grow_rate, in, np, sparse)
                  : run_pairs<false, false, kScatter>(c, mu, grow_rate, in, np, sparse);
}

}  // namespace

ContactTally compute_pair_forces(const ContactLaw& c, double mu, double grow_rate,
                                 const ParticleStore& p, const PackingBox& box, NeighborState& nb,
                                 bool sparse, bool scatter, PairForces& out) {
  const Inputs in{raw(p.position),
                  raw(p.velocity),
                  raw(p.omega),
                  p.radius.data(),
                  p.target_radius.data(),
                  out.eta.data(),
                  out.r_min.data(),
                  nb.pairs.data(),
                  raw(nb.history),
                  raw(out.force),
                  raw(out.n_cross_ft),
                  scatter ? raw(out.sum_force) : nullptr,
                  scatter ? raw(out.sum_ncf) : nullptr,
                  out.touched.data(),
                  box.lx,
                  box.ly};
  out.scattered = scatter;
  out.check_touched = !scatter && sparse;
  const std::size_t np = nb.pairs.size();
  return scatter ? run_law<true>(c, mu, grow_rate, in, np, sparse)
                 : run_law<false>(c, mu, grow_rate, in, np, sparse);
}

}  // namespace mgcd::dem::detail
