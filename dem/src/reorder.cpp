#include "reorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mgcd/core/assert.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {

constexpr std::size_t kGrain = 4096;
constexpr int kBits = 10;  // per axis: 2^10 cells along each side of the box

// Spreads the low 10 bits of v so that two zeros separate consecutive bits.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x3FF;
  v = (v | (v << 16)) & 0x30000FF;
  v = (v | (v << 8)) & 0x300F00F;
  v = (v | (v << 4)) & 0x30C30C3;
  v = (v | (v << 2)) & 0x9249249;
  return v;
}

std::uint64_t cell(double u, double lo, double extent) {
  const double c = std::floor((u - lo) / extent * static_cast<double>(1 << kBits));
  return static_cast<std::uint64_t>(std::clamp(c, 0.0, static_cast<double>((1 << kBits) - 1)));
}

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
                       const PackingBox& box, ReorderScratch& s) {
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
  const double z_extent = std::max(z.hi - z.lo, 1e-12);
  s.key.resize(n);
  s.order.resize(n);
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Vec3d& x = p.position[i];
      const double wx = x.x() - box.lx * std::floor(x.x() / box.lx);
      const double wy = x.y() - box.ly * std::floor(x.y() / box.ly);
      s.key[i] = spread3(cell(wx, 0.0, box.lx)) | (spread3(cell(wy, 0.0, box.ly)) << 1) |
                 (spread3(cell(x.z(), z.lo, z_extent)) << 2);
      s.order[i] = static_cast<std::uint32_t>(i);
    }
  });
  radix_sort(s.order, s.order_tmp, 3 * kBits, [&](std::uint32_t i) { return s.key[i]; },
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
  permute(nb.pairs, s.pair_order, s.pairs);
  permute(nb.history, s.pair_order, s.history);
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
