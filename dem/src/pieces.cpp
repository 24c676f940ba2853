#include "pieces.hpp"

#include <algorithm>

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem::detail {

namespace {

// A piece's work in units of a listed pair's touching test: a touching pair's law costs about
// three more, a particle's closing kick, wall test and sums about two. (The renumbering's first
// split weighs a particle more: morton_split.hpp.)
constexpr std::size_t kTouchingCost = 3;
constexpr std::size_t kParticleCost = 2;

}  // namespace

void make_leaves(std::size_t n, PieceLayout& out) {
  std::vector<std::size_t> bounds;
  par::piece_bounds(0, n, kTallyGrain, bounds);
  out.n = n;
  out.leaf.assign(bounds.begin(), bounds.end());
}

void leaf_costs(const std::vector<std::uint32_t>& i_start,
                const std::vector<std::uint32_t>& leaf_touching, const PieceLayout& layout,
                std::vector<double>& out) {
  const std::size_t leaves = layout.leaf.size() - 1;
  out.resize(leaves);
  for (std::size_t l = 0; l < leaves; ++l) {
    const std::uint32_t b = layout.leaf[l], e = layout.leaf[l + 1];
    const std::size_t touching = l < leaf_touching.size() ? leaf_touching[l] : 0;
    out[l] = static_cast<double>(std::size_t{i_start[e] - i_start[b]} +
                                 kTouchingCost * touching + kParticleCost * (e - b));
  }
}

void build_pieces(std::size_t pieces, const PairList& pairs,
                  const std::vector<std::uint32_t>& i_start, const std::vector<double>& leaf_cost,
                  PieceLayout& out) {
  const std::size_t n = out.n;
  const std::size_t leaves = out.leaf.size() - 1;
  const std::size_t want = std::clamp<std::size_t>(pieces, 1, std::max<std::size_t>(leaves, 1));
  auto cost = [&](std::size_t l) { return l < leaf_cost.size() ? leaf_cost[l] : 1.0; };
  double total = 0.0;
  for (std::size_t l = 0; l < leaves; ++l) total += cost(l);

  // Cut after the leaf where the running cost first reaches m / want of the total.
  out.first.assign(1, 0);
  out.leaf_of.assign(1, 0);
  double run = 0.0;
  for (std::size_t l = 0; l + 1 < leaves && out.first.size() < want; ++l) {
    run += cost(l);
    // Cut where the running cost reaches the next share, or where every leaf left must start
    // a piece of its own to make `want` pieces.
    const std::size_t started = out.first.size();
    if (run * static_cast<double>(want) >= total * static_cast<double>(started) ||
        leaves - (l + 1) <= want - started) {
      out.first.push_back(out.leaf[l + 1]);
      out.leaf_of.push_back(static_cast<std::uint32_t>(l + 1));
    }
  }
  out.first.push_back(static_cast<std::uint32_t>(n));
  out.leaf_of.push_back(static_cast<std::uint32_t>(leaves));
  const std::size_t p = out.first.size() - 1;
  out.pair_first.resize(p + 1);
  for (std::size_t m = 0; m <= p; ++m) out.pair_first[m] = i_start[out.first[m]];

  // Cross pairs: count them per (source piece, receiving piece), then place them.
  out.bucket.assign(p * p, 0);
  auto receiver = [&](std::uint32_t j) {
    return static_cast<std::size_t>(std::upper_bound(out.first.begin(), out.first.end(), j) -
                                    out.first.begin()) -
           1;
  };
  par::parallel_for(0, p, 1, [&](std::size_t s0, std::size_t s1) {
    for (std::size_t s = s0; s < s1; ++s) {
      const std::uint32_t end = out.first[s + 1];
      std::uint32_t* row = out.bucket.data() + s * p;
      for (std::size_t q = out.pair_first[s]; q < out.pair_first[s + 1]; ++q)
        if (pairs[q].j >= end) ++row[receiver(pairs[q].j)];
    }
  });
  // Offsets: cross pairs by source; incoming by receiver, then source (so ascending pair order).
  out.cross_first.assign(p + 1, 0);
  out.in_first.assign(p + 1, 0);
  for (std::size_t s = 0; s < p; ++s) {
    std::uint32_t c = 0;
    for (std::size_t r = 0; r < p; ++r) c += out.bucket[s * p + r];
    out.cross_first[s + 1] = out.cross_first[s] + c;
  }
  std::uint32_t at = 0;
  for (std::size_t r = 0; r < p; ++r) {
    out.in_first[r] = at;
    for (std::size_t s = 0; s < p; ++s) {
      const std::uint32_t c = out.bucket[s * p + r];
      out.bucket[s * p + r] = at;
      at += c;
    }
  }
  out.in_first[p] = at;
  out.cross.resize(at);
  out.incoming.resize(at);
  par::parallel_for(0, p, 1, [&](std::size_t s0, std::size_t s1) {
    for (std::size_t s = s0; s < s1; ++s) {
      const std::uint32_t end = out.first[s + 1];
      std::uint32_t* cursor = out.bucket.data() + s * p;
      std::uint32_t c = out.cross_first[s];
      for (std::size_t q = out.pair_first[s]; q < out.pair_first[s + 1]; ++q) {
        const std::uint32_t j = pairs[q].j;
        if (j < end) continue;
        out.incoming[cursor[receiver(j)]++] = c;
        out.cross[c++] = static_cast<std::uint32_t>(q);
      }
    }
  });
}

}  // namespace mgcd::dem::detail
