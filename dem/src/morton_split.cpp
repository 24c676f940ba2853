#include "mgcd/dem/morton_split.hpp"

#include <algorithm>

#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/measures.hpp"

namespace mgcd::dem {

std::uint32_t balanced_split(std::span<const std::uint64_t> weight) {
  std::uint64_t total = 0;
  for (std::uint64_t w : weight) total += w;
  // |2 below - total| is smallest where below comes nearest half the total.
  std::uint32_t best = 1;
  std::uint64_t below = weight.empty() ? 0 : weight[0], best_gap = ~std::uint64_t{0};
  for (std::uint32_t c = 1; c < kZCells && c < weight.size(); ++c) {
    const std::uint64_t twice = 2 * below;
    const std::uint64_t gap = twice > total ? twice - total : total - twice;
    if (gap < best_gap) {
      best_gap = gap;
      best = c;
    }
    below += weight[c];
  }
  return best;
}

void add_split_weights(const ParticleStore& p, const PackingBox& box, std::span<const Pair> pairs,
                       const MortonFrame& f, std::span<const std::uint64_t> global_slot,
                       const std::uint8_t* owned, std::vector<std::uint64_t>& weight) {
  weight.resize(kZCells, 0);
  const bool global = !global_slot.empty();
  for (std::size_t k = 0; k < p.size(); ++k)
    if (owned == nullptr || owned[k] != 0) weight[z_cell(p.position[k].z(), f)] += kParticleWeight;
  using Histogram = std::vector<std::uint64_t>;
  const Histogram pair_weight = par::reduce(
      std::size_t{0}, pairs.size(), 16384, Histogram(kZCells, 0),
      [&](std::size_t b, std::size_t e, Histogram acc) {
        for (std::size_t q = b; q < e; ++q) {
          const Pair& pr = pairs[q];
          const std::uint32_t lower =
              global && global_slot[pr.j] < global_slot[pr.i] ? pr.j : pr.i;
          if (owned != nullptr && owned[lower] == 0) continue;
          // (|branch| is the same bits with the ends swapped: the one-process and the rank's
          // orientation of a pair give the same test.)
          const double sum = p.radius[pr.i] + p.radius[pr.j];
          const bool touch = branch(p, box, pr).squaredNorm() < sum * sum;
          acc[z_cell(p.position[lower].z(), f)] += 1 + (touch ? kTouchingWeight : 0);
        }
        return acc;
      },
      [](Histogram a, const Histogram& b) {
        for (std::size_t c = 0; c < a.size(); ++c) a[c] += b[c];
        return a;
      });
  for (std::size_t c = 0; c < kZCells; ++c) weight[c] += pair_weight[c];
}

}  // namespace mgcd::dem
