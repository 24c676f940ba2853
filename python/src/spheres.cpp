#include "spheres.hpp"

#include <algorithm>
#include <cmath>

#include "mgcd/core/parallel.hpp"

namespace mgcd::python {

namespace {

constexpr std::size_t kSphereGrain = std::size_t{1} << 14;
constexpr std::size_t kPairBlock = std::size_t{1} << 14;  // fixed blocks: the output order

std::size_t block_count(std::size_t pairs) { return (pairs + kPairBlock - 1) / kPairBlock; }

}  // namespace

std::size_t sphere_boxes(const double* centers, const double* radii, std::size_t n,
                         std::vector<Aabb>& boxes) {
  boxes.resize(n);
  return par::reduce(
      0, n, kSphereGrain, n,
      [&](std::size_t b, std::size_t e, std::size_t first_bad) {
        for (std::size_t i = b; i < e; ++i) {
          const double* c = centers + 3 * i;
          const double r = radii[i];
          bool good = std::isfinite(r) && r >= 0.0;
          for (int k = 0; k < 3; ++k) {
            good = good && std::isfinite(c[k]);
            boxes[i].lo[k] = c[k] - r;
            boxes[i].hi[k] = c[k] + r;
          }
          if (!good) first_bad = std::min(first_bad, i);
        }
        return first_bad;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
}

std::size_t mark_touching(std::span<const Pair> pairs, const double* centers, const double* radii,
                          const Domain& domain, SphereScratch& scratch) {
  const std::size_t blocks = block_count(pairs.size());
  scratch.touching.resize(pairs.size());
  scratch.block_start.resize(blocks);
  const double period[3] = {domain.periodic[0] ? domain.period(0) : 0.0,
                            domain.periodic[1] ? domain.period(1) : 0.0,
                            domain.periodic[2] ? domain.period(2) : 0.0};
  par::parallel_for(0, blocks, 1, [&](std::size_t bb, std::size_t be) {
    for (std::size_t blk = bb; blk < be; ++blk) {
      const std::size_t b = blk * kPairBlock, e = std::min(pairs.size(), b + kPairBlock);
      std::size_t kept = 0;
      for (std::size_t k = b; k < e; ++k) {
        const Pair& p = pairs[k];
        const double* ci = centers + 3 * std::size_t{p.i};
        const double* cj = centers + 3 * std::size_t{p.j};
        const double dx = ci[0] - (cj[0] + p.shift[0] * period[0]);
        const double dy = ci[1] - (cj[1] + p.shift[1] * period[1]);
        const double dz = ci[2] - (cj[2] + p.shift[2] * period[2]);
        const double reach = radii[p.i] + radii[p.j];
        const bool touch = dx * dx + dy * dy + dz * dz <= reach * reach;
        scratch.touching[k] = touch;
        kept += touch;
      }
      scratch.block_start[blk] = kept;
    }
  });
  return par::exclusive_scan(scratch.block_start);
}

void write_touching(std::span<const Pair> pairs, const SphereScratch& scratch, std::int64_t* ij,
                    std::int8_t* shifts) {
  par::parallel_for(0, block_count(pairs.size()), 1, [&](std::size_t bb, std::size_t be) {
    for (std::size_t blk = bb; blk < be; ++blk) {
      const std::size_t b = blk * kPairBlock, e = std::min(pairs.size(), b + kPairBlock);
      std::size_t out = scratch.block_start[blk];
      for (std::size_t k = b; k < e; ++k) {
        if (!scratch.touching[k]) continue;
        ij[2 * out] = pairs[k].i;
        ij[2 * out + 1] = pairs[k].j;
        if (shifts)
          for (int a = 0; a < 3; ++a) shifts[3 * out + a] = pairs[k].shift[a];
        ++out;
      }
    }
  });
}

}  // namespace mgcd::python
