#include "mgcd/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::dem {

namespace {

constexpr std::size_t kGrain = 4096;      // particles per parallel piece
constexpr std::size_t kPairBlock = 8192;  // candidate pairs per filter/merge block

Aabb skin_box(const Vec3d& x, double r, double half_skin) {
  const double h = r + half_skin;
  return Aabb{{x.x() - h, x.y() - h, x.z() - h}, {x.x() + h, x.y() + h, x.z() + h}};
}

double wrap(double x, double l) {
  if (x >= 0.0 && x < l) return x;
  double w = x - l * std::floor(x / l);
  if (w >= l) w = 0.0;  // x a hair below 0: x - l * (-1) rounds to l
  return w;
}

}  // namespace

NeighborList::NeighborList(const DetectorOptions& options, MultigridBinning binning)
    : detector_(std::make_unique<Multigrid>(options, binning)) {}
NeighborList::~NeighborList() = default;
NeighborList::NeighborList(NeighborList&&) noexcept = default;
NeighborList& NeighborList::operator=(NeighborList&&) noexcept = default;

const DetectStats& NeighborList::detect_stats() const noexcept { return detector_->stats(); }

std::string NeighborList::rebuild(ParticleStore& p, const PackingBox& box, double skin,
                                  NeighborState& state) {
  const std::size_t n = p.size();
  const double half_skin = 0.5 * skin;
  boxes_.resize(n);
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Vec3d& x = p.position[i];
      x.x() = wrap(x.x(), box.lx);
      x.y() = wrap(x.y(), box.ly);
      boxes_[i] = skin_box(x, p.radius[i], half_skin);
    }
  });
  Domain domain;
  domain.lo = {0.0, 0.0, 0.0};
  domain.hi = {box.lx, box.ly, box.height};
  domain.periodic = {true, true, false};
  if (Status st = detector_->detect(boxes_, domain, candidates_); !st.ok())
    return "neighbour list: contact detection failed: " + st.message;

  // Keep the candidates whose spheres are within R_i + R_j + skin; carry their history.
  const std::size_t c = candidates_.size();
  const std::size_t blocks = (c + kPairBlock - 1) / kPairBlock;
  keep_.resize(c);
  block_count_.assign(blocks + 1, 0);
  par::parallel_for(0, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      std::uint32_t kept = 0;
      const std::size_t e = std::min(c, (b + 1) * kPairBlock);
      for (std::size_t q = b * kPairBlock; q < e; ++q) {
        const Pair& pr = candidates_[q];
        const Vec3d d = p.position[pr.i] - p.position[pr.j] -
                        Vec3d(pr.shift[0] * box.lx, pr.shift[1] * box.ly, 0.0);
        const double reach = p.radius[pr.i] + p.radius[pr.j] + skin;
        const bool k = d.squaredNorm() <= reach * reach;
        keep_[q] = k ? 1 : 0;
        kept += k ? 1u : 0u;
      }
      block_count_[b] = kept;
    }
  });
  const std::uint32_t total = par::exclusive_scan(block_count_);
  if (total > (std::numeric_limits<std::uint32_t>::max() >> 1))
    return "neighbour list: more than 2^31 - 1 pairs (reduce the skin or the particle count)";
  new_pairs_.resize(total);
  new_history_.resize(total);
  const PairList& old = state.pairs;
  par::parallel_for(0, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t s = b * kPairBlock, e = std::min(c, (b + 1) * kPairBlock);
      std::size_t out = block_count_[b];
      auto it = std::lower_bound(old.begin(), old.end(), pair_key(candidates_[s]),
                                 [](const Pair& a, std::uint64_t k) { return pair_key(a) < k; });
      std::size_t o = static_cast<std::size_t>(it - old.begin());
      for (std::size_t q = s; q < e; ++q) {
        if (!keep_[q]) continue;
        const std::uint64_t key = pair_key(candidates_[q]);
        while (o < old.size() && pair_key(old[o]) < key) ++o;
        new_pairs_[out] = candidates_[q];
        new_history_[out] =
            (o < old.size() && pair_key(old[o]) == key) ? state.history[o] : Vec3d::Zero();
        ++out;
      }
    }
  });
  state.pairs.swap(new_pairs_);
  state.history.swap(new_history_);
  state.ref_position = p.position;
  state.ref_radius = p.radius;
  ++state.builds;
  state.detector_pairs = c;
  build_incidence(state.pairs, n);
  return {};
}

void NeighborList::rebuild_incidence(const NeighborState& state, std::size_t n) {
  build_incidence(state.pairs, n);
}

void NeighborList::build_incidence(const PairList& pairs, std::size_t n) {
  // Particle k's pairs where it is i are a contiguous run of the sorted list; those where it is
  // j come from a stable radix sort of the pair indices by j. Run heads mark their particle
  // (parallel), then particles without pairs take the next start (a serial O(n) sweep).
  const std::size_t np = pairs.size();
  std::vector<std::uint32_t>& by_j = incidence_.j_pairs;
  std::vector<std::uint32_t>& start_i = incidence_.i_start;
  std::vector<std::uint32_t>& start_j = incidence_.j_start;
  by_j.resize(np);
  par::parallel_for(0, np, 16384, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) by_j[q] = static_cast<std::uint32_t>(q);
  });
  radix_sort(
      by_j, by_j_tmp_, bits_for(n + 1),
      [&pairs](std::uint32_t q) { return std::uint64_t{pairs[q].j}; }, radix_);
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  start_i.assign(n + 1, kNone);
  start_j.assign(n + 1, kNone);
  par::parallel_for(0, np, 16384, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) {
      const std::uint32_t i = pairs[q].i, j = pairs[by_j[q]].j;
      if (q == 0 || pairs[q - 1].i != i) start_i[i] = static_cast<std::uint32_t>(q);
      if (q == 0 || pairs[by_j[q - 1]].j != j) start_j[j] = static_cast<std::uint32_t>(q);
    }
  });
  start_i[n] = start_j[n] = static_cast<std::uint32_t>(np);
  for (std::size_t k = n; k-- > 0;) {
    if (start_i[k] == kNone) start_i[k] = start_i[k + 1];
    if (start_j[k] == kNone) start_j[k] = start_j[k + 1];
  }
}

}  // namespace mgcd::dem
