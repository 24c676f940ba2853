#include "reorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mgcd/core/assert.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/morton_split.hpp"

namespace mgcd::dem::detail {

namespace {

constexpr std::size_t kGrain = 4096;

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  par::parallel_for(0, v.size(), kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) tmp[k] = v[order[k]];
  });
  v.swap(tmp);
}

}  // namespace

void reorder_particles(ParticleStore& p, NeighborState& nb, std::vector<Vec3d>& wall_history,
                       const PackingBox& box, ReorderScratch& s, PairBuffers spare) {
  const std::size_t n = p.size();
  MGCD_ASSERT(nb.history.size() == nb.pairs.size(), "one tangential history per listed pair");
  MGCD_ASSERT(wall_history.size() == n, "one wall history per particle");
  if (n < 2) return;
  struct Range {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
  };
  const Range z = par::reduce(
      std::size_t{0}, n, kGrain, Range{},
      [&](std::size_t b, std::size_t e, Range r) {
        for (std::size_t i = b; i < e; ++i) {
          r.lo = std::min(r.lo, p.position[i].z());
          r.hi = std::max(r.hi, p.position[i].z());
        }
        return r;
      },
      [](Range a, const Range& b) {
        a.lo = std::min(a.lo, b.lo);
        a.hi = std::max(a.hi, b.hi);
        return a;
      });
  MortonFrame frame{z.lo, morton_z_extent(z.lo, z.hi)};
  s.weight.assign(kZCells, 0);
  add_split_weights(p, box, nb.pairs, frame, {}, nullptr, s.weight);
  frame.split = balanced_split(s.weight);
  s.key.resize(n);
  s.order.resize(n);
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      s.key[i] = split_morton_key(p.position[i], box, frame);
      s.order[i] = static_cast<std::uint32_t>(i);
    }
  });
  radix_sort(s.order, s.order_tmp, 3 * kMortonBits + 1, [&](std::uint32_t i) { return s.key[i]; },
             s.radix);
  s.inverse.resize(n);
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) s.inverse[s.order[k]] = static_cast<std::uint32_t>(k);
  });

  p.permute(s.order);
  std::vector<Vec3d> t3;
  permute(wall_history, s.order, t3);
  if (nb.ref_position.size() == n) {  // (empty before the first build)
    permute(nb.ref_position, s.order, t3);
    std::vector<double> t1;
    permute(nb.ref_radius, s.order, t1);
  }

  // Renumber the pairs; a pair whose ends swap order sees j's image from the other side.
  const std::size_t np = nb.pairs.size();
  par::parallel_for(0, np, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) {
      Pair& pr = nb.pairs[q];
      std::uint32_t i = s.inverse[pr.i], j = s.inverse[pr.j];
      if (i > j) {
        std::swap(i, j);
        for (auto& c : pr.shift) c = static_cast<std::int8_t>(-c);
        nb.history[q] = -nb.history[q];
      }
      pr.i = i;
      pr.j = j;
    }
  });
  s.pair_order.resize(np);
  par::parallel_for(0, np, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) s.pair_order[q] = static_cast<std::uint32_t>(q);
  });
  const int b = bits_for(n);
  radix_sort(s.pair_order, s.pair_order_tmp, 2 * b,
             [&](std::uint32_t q) {
               return (std::uint64_t{nb.pairs[q].i} << b) | std::uint64_t{nb.pairs[q].j};
             },
             s.radix);
  permute(nb.pairs, s.pair_order, spare.pairs);
  permute(nb.history, s.pair_order, spare.history);
  if constexpr (asserts_enabled()) {
    for (std::size_t q = 0; q < np; ++q) {
      MGCD_ASSERT(nb.pairs[q].i < nb.pairs[q].j && nb.pairs[q].j < n,
                  "a renumbered pair needs i < j < n");
      MGCD_ASSERT(q == 0 || pair_key(nb.pairs[q - 1]) < pair_key(nb.pairs[q]),
                  "renumbered pairs sorted by (i, j)");
    }
  }
}

}  // namespace mgcd::dem::detail
