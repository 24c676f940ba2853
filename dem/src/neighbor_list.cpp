#include "mgcd/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>

#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/pair_filter.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::dem {

namespace {

constexpr std::size_t kGrain = 4096;      // particles per parallel piece
constexpr std::size_t kPairBlock = 8192;  // listed pairs per block of the history carry
// Listed pairs from which a build gives its scratch back (memory over the next build's speed).
constexpr std::size_t kLeanPairs = std::size_t{1} << 20;
// The incidence's counting sort: a piece per this many pairs, at most kIncidencePieces (each
// piece clears and sweeps a row of n counters).
constexpr std::size_t kIncidencePiece = 32768;
constexpr std::size_t kIncidencePieces = 4;

Aabb skin_box(const Vec3d& x, double r, double half_skin) {
  const double h = r + half_skin;
  return Aabb{{x.x() - h, x.y() - h, x.z() - h}, {x.x() + h, x.y() + h, x.z() + h}};
}

Domain packing_domain(const PackingBox& box) {
  Domain domain;
  domain.lo = {0.0, 0.0, 0.0};
  domain.hi = {box.lx, box.ly, box.height};
  domain.periodic = {true, true, false};
  return domain;
}

// The list's narrow phase, run inside the detector on the box pairs it found, before it sorts
// them (Detector::detect_filtered): a pair is listed when its listed spheres overlap (within
// R_i + m_i + R_j + m_j + skin) and, with a pair mask, when one of its ends is kept. Compacted
// in place, branch free (about half the candidates are dropped).
class ListedPairs final : public PairFilter {
 public:
  ListedPairs(const double* x, const double* listed_radius, double skin, const PackingBox& box,
              const std::uint8_t* mask)
      : x_(x), rad_(listed_radius), skin_(skin), lx_(box.lx), ly_(box.ly), mask_(mask) {}

  std::size_t keep(std::span<Pair> pairs) const override {
    return mask_ != nullptr ? compact<true>(pairs) : compact<false>(pairs);
  }

 private:
  template <bool kMasked>
  std::size_t compact(std::span<Pair> pairs) const {
    Pair* __restrict cand = pairs.data();
    const double* __restrict x = x_;
    const double* __restrict rad = rad_;  // R_k + m_k
    std::size_t kept = 0;
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      const Pair pr = cand[q];
      const double dx = x[3 * pr.i] - x[3 * pr.j] - pr.shift[0] * lx_;
      const double dy = x[3 * pr.i + 1] - x[3 * pr.j + 1] - pr.shift[1] * ly_;
      const double dz = x[3 * pr.i + 2] - x[3 * pr.j + 2];
      const double reach = rad[pr.i] + rad[pr.j] + skin_;
      cand[kept] = pr;
      bool keep = dx * dx + dy * dy + dz * dz <= reach * reach;
      if constexpr (kMasked) keep = keep && (mask_[pr.i] | mask_[pr.j]) != 0;
      kept += keep ? 1 : 0;
    }
    return kept;
  }

  const double* x_;
  const double* rad_;
  double skin_, lx_, ly_;
  const std::uint8_t* mask_;
};

double wrap(double x, double l) {
  if (x >= 0.0 && x < l) return x;
  double w = x - l * std::floor(x / l);
  if (w >= l) w = 0.0;  // x a hair below 0: x - l * (-1) rounds to l
  return w;
}

}  // namespace

double speed_margin(double speed, double radius, double v_ref, double skin,
                    const SpeedMargins& margins, const PackingBox& box) noexcept {
  if (!(v_ref >= 0.0) || !(speed > v_ref)) return 0.0;
  // Listed radii R + m + skin/2 stay below a quarter of the shorter periodic side, so that two
  // listed spheres reach less than half a side (one image per pair, as check_state demands of
  // the radii alone).
  const double half_skin = 0.5 * skin;
  const double l_cap = 0.24 * std::min(box.lx, box.ly) - half_skin;
  const double max_margin = (margins.max_ratio - 1.0) * half_skin;
  // v_ref = 0 (most at rest): the moving ones get the largest margin.
  const double want = v_ref > 0.0 ? half_skin * (speed / v_ref - 1.0) : max_margin;
  return std::max(0.0, std::min({want, max_margin, l_cap - radius}));
}

NeighborList::NeighborList(const DetectorOptions& options, MultigridBinning binning)
    : detector_(std::make_unique<Multigrid>(options, binning)) {}
NeighborList::~NeighborList() = default;
NeighborList::NeighborList(NeighborList&&) noexcept = default;
NeighborList& NeighborList::operator=(NeighborList&&) noexcept = default;

const DetectStats& NeighborList::detect_stats() const noexcept { return detector_->stats(); }

double NeighborList::reference_speed(const ParticleStore& p, const SpeedMargins& margins) {
  const std::size_t n = p.size();
  if (!(margins.quantile > 0.0 && margins.quantile < 1.0) || !(margins.max_ratio > 1.0) || n < 2)
    return -1.0;
  speed_.resize(n);
  const auto max = [](double a, double b) { return std::max(a, b); };
  const double v_max = par::reduce(std::size_t{0}, n, kGrain, 0.0, [&](std::size_t b, std::size_t e, double acc) {
    for (std::size_t i = b; i < e; ++i) {
      const double v = p.velocity[i].norm();
      speed_[i] = std::isfinite(v) ? v : 0.0;  // (a NaN speed is the stability guard's to report)
      acc = std::max(acc, speed_[i]);
    }
    return acc;
  }, max);
  const auto k = static_cast<std::size_t>(margins.quantile * static_cast<double>(n - 1));
  if (!(v_max > 0.0)) return 0.0;
  // The k-th smallest speed without a serial pass over all of them: count the speeds per bucket
  // of [0, v_max] (a monotone map, in parallel), then select inside the bucket holding rank k.
  constexpr std::size_t kBuckets = 1024;
  const double scale = static_cast<double>(kBuckets) / v_max;
  auto bucket = [&](double v) {
    return std::min(kBuckets - 1, static_cast<std::size_t>(v * scale));
  };
  using Counts = std::vector<std::uint32_t>;
  const Counts counts = par::reduce(
      std::size_t{0}, n, kGrain, Counts(kBuckets, 0),
      [&](std::size_t b, std::size_t e, Counts acc) {
        for (std::size_t i = b; i < e; ++i) ++acc[bucket(speed_[i])];
        return acc;
      },
      [](Counts a, const Counts& b) {
        for (std::size_t c = 0; c < kBuckets; ++c) a[c] += b[c];
        return a;
      });
  std::size_t below = 0, hit = 0;
  while (below + counts[hit] <= k) below += counts[hit++];
  using Values = std::vector<double>;
  Values in_bucket = par::reduce(
      std::size_t{0}, n, kGrain, Values{},
      [&](std::size_t b, std::size_t e, Values acc) {
        for (std::size_t i = b; i < e; ++i)
          if (bucket(speed_[i]) == hit) acc.push_back(speed_[i]);
        return acc;
      },
      [](Values a, const Values& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
      });
  const auto r = static_cast<std::ptrdiff_t>(k - below);
  std::nth_element(in_bucket.begin(), in_bucket.begin() + r, in_bucket.end());
  return in_bucket[static_cast<std::size_t>(r)];
}

std::string NeighborList::rebuild(ParticleStore& p, const PackingBox& box, double skin,
                                  NeighborState& state, const SpeedMargins& margins) {
  const std::size_t n = p.size();
  if (!pair_mask_.empty() && pair_mask_.size() != n)  // (before anything is touched)
    return "neighbour list: a pair mask of " + std::to_string(pair_mask_.size()) +
           " entries for " + std::to_string(n) + " particles";
  const double half_skin = 0.5 * skin;
  boxes_.resize(n);
  new_ref_position_.resize(n);
  new_ref_radius_.resize(n);
  std::optional<par::ProfileLabel> label(std::in_place, "detect: boxes");
  const double v_ref = v_ref_override_ ? *v_ref_override_ : reference_speed(p, margins);
  const bool with_margins = v_ref >= 0.0;
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Vec3d& x = p.position[i];
      x.x() = wrap(x.x(), box.lx);
      x.y() = wrap(x.y(), box.ly);
      const double m = with_margins ? speed_margin(p.velocity[i].norm(), p.radius[i], v_ref, skin,
                                                   margins, box)
                                    : 0.0;
      const double listed = p.radius[i] + m;
      boxes_[i] = skin_box(x, listed, half_skin);
      new_ref_position_[i] = x;
      new_ref_radius_[i] = listed;
    }
  });
  label.emplace("detect: multigrid");
  // With a pair mask, a pair with neither end kept is dropped as well.
  const ListedPairs listed(p.position.data()->data(), new_ref_radius_.data(), skin, box,
                           pair_mask_.empty() ? nullptr : pair_mask_.data());
  if (Status st = detector_->detect_filtered(boxes_, packing_domain(box), listed, new_pairs_);
      !st.ok())
    return "neighbour list: contact detection failed: " + st.message;

  // new_pairs_ holds the listed pairs (the detector's output), sorted by (i, j): carry their
  // history from the old list.
  label.emplace("detect: history");
  const std::size_t total = new_pairs_.size();
  if (total > (std::numeric_limits<std::uint32_t>::max() >> 1))
    return "neighbour list: more than 2^31 - 1 pairs (reduce the skin or the particle count)";
  new_history_.resize(total);
  const PairList& old = state.pairs;
  const std::size_t blocks = (total + kPairBlock - 1) / kPairBlock;
  par::parallel_for(0, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t s = b * kPairBlock, e = std::min(total, s + kPairBlock);
      auto it = std::lower_bound(old.begin(), old.end(), pair_key(new_pairs_[s]),
                                 [](const Pair& a, std::uint64_t k) { return pair_key(a) < k; });
      std::size_t o = static_cast<std::size_t>(it - old.begin());
      for (std::size_t q = s; q < e; ++q) {
        const std::uint64_t key = pair_key(new_pairs_[q]);
        while (o < old.size() && pair_key(old[o]) < key) ++o;
        new_history_[q] =
            (o < old.size() && pair_key(old[o]) == key) ? state.history[o] : Vec3d::Zero();
      }
    }
  });
  state.pairs.swap(new_pairs_);
  state.history.swap(new_history_);
  state.ref_position.swap(new_ref_position_);
  state.ref_radius.swap(new_ref_radius_);
  ++state.builds;
  state.detector_pairs = detector_->stats().pairs;
  label.emplace("detect: incidence");
  build_incidence(state.pairs, n);
  // A big list does not keep its second buffers between builds (after the swaps they hold the
  // last list's data): about 36 bytes per listed pair, against a few per cent more time for the
  // next build to fault them in again.
  if (state.pairs.size() >= kLeanPairs) {
    PairList().swap(new_pairs_);
    std::vector<Vec3d>().swap(new_history_);
    std::vector<Vec3d>().swap(new_ref_position_);
    std::vector<double>().swap(new_ref_radius_);
    std::vector<double>().swap(speed_);
  }
  return {};
}

void NeighborList::rebuild_incidence(const NeighborState& state, std::size_t n) {
  build_incidence(state.pairs, n);
}

void NeighborList::set_j_incidence(bool on) { j_incidence_ = on; }

void NeighborList::restore(const NeighborState& state, std::size_t n, const PackingBox& box,
                           double skin) {
  build_incidence(state.pairs, n);
  if (state.builds == 0 || state.ref_position.size() != n || state.ref_radius.size() != n) return;
  boxes_.resize(n);
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      boxes_[i] = skin_box(state.ref_position[i], state.ref_radius[i], 0.5 * skin);
  });
  // The same boxes as the build's, so the same levels and statistics; the pairs found are not
  // needed, so none is kept (or sorted).
  struct KeepNone final : PairFilter {
    std::size_t keep(std::span<Pair>) const override { return 0; }
  };
  (void)detector_->detect_filtered(boxes_, packing_domain(box), KeepNone{}, new_pairs_);
}

void NeighborList::build_incidence(const PairList& pairs, std::size_t n) {
  build_i_starts(pairs, n);
  if (j_incidence_) {
    build_j_incidence(pairs, n);
  } else {
    incidence_.j_start.clear();
    incidence_.j_pairs.clear();
  }
}

void NeighborList::build_i_starts(const PairList& pairs, std::size_t n) {
  // Particle k's i-pairs are the run of the sorted list from the first pair with i >= k: the
  // head of each run writes the starts of its particle and of every particle without pairs
  // just before it, so each start is written once, by one piece.
  const std::size_t np = pairs.size();
  std::vector<std::uint32_t>& start_i = incidence_.i_start;
  start_i.resize(n + 1);
  par::parallel_for(0, np, kPairBlock, [&](std::size_t b, std::size_t e) {
    const Pair* __restrict pr = pairs.data();
    std::uint32_t* __restrict start = start_i.data();
    for (std::size_t q = b; q < e; ++q) {
      const std::size_t lo = q == 0 ? 0 : std::size_t{pr[q - 1].i} + 1;
      for (std::size_t k = lo; k <= pr[q].i; ++k) start[k] = static_cast<std::uint32_t>(q);
    }
  });
  const std::size_t after = np == 0 ? 0 : std::size_t{pairs[np - 1].i} + 1;
  std::fill(start_i.begin() + static_cast<std::ptrdiff_t>(after), start_i.end(),
            static_cast<std::uint32_t>(np));
}

void NeighborList::build_j_incidence(const PairList& pairs, std::size_t n) {
  // Particle k's pairs where it is j come from a counting sort of the pair indices by j: each
  // piece of the list counts its j's into its own row of n counters, one backward sweep over
  // the particles turns the rows into cursors, and each piece scatters its pair indices. The
  // stable order by (j, pair index) is unique, so neither the pieces nor the thread count
  // change the result. (Only the reference gather, ForceStage::kGather, reads it.)
  const std::size_t np = pairs.size();
  std::vector<std::uint32_t>& by_j = incidence_.j_pairs;
  std::vector<std::uint32_t>& start_j = incidence_.j_start;
  const std::size_t pieces = std::clamp<std::size_t>(np / kIncidencePiece, 1, kIncidencePieces);
  const std::size_t rows = n + 1;
  by_j.resize(np);
  start_j.resize(n + 1);
  j_cursor_.resize(pieces * rows);
  auto piece_begin = [&](std::size_t b) { return np * b / pieces; };
  par::parallel_for(0, pieces, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      std::uint32_t* __restrict count = j_cursor_.data() + b * rows;
      std::fill(count, count + rows, 0u);
      for (std::size_t q = piece_begin(b), q1 = piece_begin(b + 1); q < q1; ++q) ++count[pairs[q].j];
    }
  });
  start_j[n] = static_cast<std::uint32_t>(np);
  std::uint32_t cursor = static_cast<std::uint32_t>(np);
  for (std::size_t k = n; k-- > 0;) {
    for (std::size_t b = pieces; b-- > 0;) {
      std::uint32_t& c = j_cursor_[b * rows + k];
      cursor -= c;
      c = cursor;
    }
    start_j[k] = cursor;
  }
  par::parallel_for(0, pieces, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      std::uint32_t* __restrict cur = j_cursor_.data() + b * rows;
      for (std::size_t q = piece_begin(b), q1 = piece_begin(b + 1); q < q1; ++q)
        by_j[cur[pairs[q].j]++] = static_cast<std::uint32_t>(q);
    }
  });
}

}  // namespace mgcd::dem
