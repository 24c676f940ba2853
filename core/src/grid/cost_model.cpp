#include "grid/cost_model.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {

// Per-item costs in seconds (one core, warm buffers, N = 1e6, the branch-free scans): binning
// one object on a level, one stencil window (cursor step + key checks), one native's box test,
// one query's box test (it reads a coarse slot far from the last one: often a cache miss), one
// query of a coarser level, the reach of a query into a coarse level with a dense cell table
// (its 2 x 2 columns' range loads) or without one (kQueryColumn: a cursor window per column, a
// seek into the coarse keys), and a fixed cost per level (parallel launches, geometry). Only
// their ratios matter. How they were measured and which plans they change:
// docs/performance.md "The cost model's calibration". The estimate knows only the queries; the
// detector scans a coarse level from its natives instead where that is cheaper
// (level_scans.cpp), which only makes a plan faster than estimated.
constexpr double kBin = 22e-9;
constexpr double kWindow = 7e-9;
constexpr double kTest = 4e-9;
constexpr double kQueryTest = 6e-9;
constexpr double kQuery = 5e-9;
constexpr double kQueryColumn = 35e-9;
constexpr double kDenseReach = 35e-9;
constexpr double kLevel = 20e-6;

struct Level {
  double n = 0.0;     // natives
  double cell = 0.0;  // largest native side
};

// Non-empty levels of a plan from the histogram (bin b goes to the level of its lower edge);
// returns their number.
int levels_of(const SizeHistogram& h, const Thresholds& th, std::array<Level, kMaxLevels>& out) {
  std::array<Level, kMaxLevels> all{};
  for (int b = 0; b < h.bins; ++b) {
    if (h.count[b] == 0.0) continue;
    const double s = h.lower_edge(b) * (1.0 + 1e-12);
    int m = 0;
    while (m < th.n && s < th.t[static_cast<std::size_t>(m)]) ++m;
    all[static_cast<std::size_t>(m)].n += h.count[b];
    all[static_cast<std::size_t>(m)].cell =
        std::max(all[static_cast<std::size_t>(m)].cell, h.s_max[b]);
  }
  all[static_cast<std::size_t>(th.n)].n += h.zeros;
  int k = 0;
  for (int m = 0; m <= th.n; ++m)
    if (all[static_cast<std::size_t>(m)].n > 0.0)
      out[static_cast<std::size_t>(k++)] = all[static_cast<std::size_t>(m)];
  return k;
}

// An empty histogram whose bins start at s_min_pos's octave and end at s_max's (at most
// kHistMaxBins: wider ranges fold into the top bin); false when there is no positive size.
bool histogram_frame(double s_min_pos, double s_max, SizeHistogram& h) {
  h = SizeHistogram{};
  if (!(s_max > 0.0) || !(s_min_pos > 0.0)) return false;
  h.first_exponent = exponent_of(s_min_pos);
  h.bins = std::min(kHistMaxBins, bin_of(s_max, h.first_exponent) + 1);
  return true;
}

}  // namespace

double SizeHistogram::lower_edge(int b) const {
  // Bins split each octave linearly: [1, 1.25, 1.5, 1.75) * 2^e.
  return std::ldexp(1.0 + static_cast<double>(b % kHistBinsPerOctave) / kHistBinsPerOctave,
                    first_exponent + b / kHistBinsPerOctave);
}

void build_histogram(std::span<const Aabb> boxes, double s_min_pos, double s_max,
                     SizeHistogram& h) {
  if (!histogram_frame(s_min_pos, s_max, h)) {
    h.zeros = static_cast<double>(boxes.size());
    return;
  }
  // Ranges too wide for the bins (> 64 octaves) fold into the top bin.
  struct Acc {
    std::array<double, kHistMaxBins> count{}, smax{};
    double zeros = 0.0;
  };
  const int e0 = h.first_exponent, last = h.bins - 1;
  const Acc acc = par::reduce(
      std::size_t{0}, boxes.size(), 16384, Acc{},
      [&](std::size_t b, std::size_t end, Acc a) {
        for (std::size_t i = b; i < end; ++i) {
          const double s = longest_side(boxes[i]);
          if (!(s > 0.0)) {
            a.zeros += 1.0;
            continue;
          }
          const int k = std::clamp(bin_of(s, e0), 0, last);
          a.count[k] += 1.0;
          a.smax[k] = std::max(a.smax[k], s);
        }
        return a;
      },
      [&](Acc a, const Acc& b) {
        for (int k = 0; k <= last; ++k) {
          a.count[k] += b.count[k];
          a.smax[k] = std::max(a.smax[k], b.smax[k]);
        }
        a.zeros += b.zeros;
        return a;
      });
  h.count = acc.count;
  h.s_max = acc.smax;
  h.zeros = acc.zeros;
}

bool WindowHistogram::to_histogram(double s_min_pos, double s_max_all, SizeHistogram& out) const {
  if (overflow) return false;
  SizeHistogram h;
  const bool any = histogram_frame(s_min_pos, s_max_all, h);
  h.zeros = zeros;
  if (!any) {
    out = h;
    return true;
  }
  const int shift = (h.first_exponent - base) * kHistBinsPerOctave;  // >= 0: s_min_pos is in
  const int last = h.bins - 1;
  for (int k = 0; k < kHistMaxBins; ++k) {
    if (count[static_cast<std::size_t>(k)] == 0.0) continue;
    const auto b = static_cast<std::size_t>(std::clamp(k - shift, 0, last));
    h.count[b] += count[static_cast<std::size_t>(k)];
    h.s_max[b] = std::max(h.s_max[b], s_max[static_cast<std::size_t>(k)]);
  }
  out = h;
  return true;
}

int window_base_for(double s) { return exponent_of(s) - kHistMaxBins / kHistBinsPerOctave / 2; }

double estimate_cost(const SizeHistogram& h, const Thresholds& thresholds, double volume,
                     Strategy strategy) {
  std::array<Level, kMaxLevels> lv;
  const int count = levels_of(h, thresholds, lv);
  if (count == 0) return 0.0;
  const double V = std::max(volume, std::numeric_limits<double>::min());
  double total_n = 0.0;
  for (int m = 0; m < count; ++m) total_n += lv[static_cast<std::size_t>(m)].n;
  double cost = 0.0, coarser = 0.0;
  for (std::size_t m = 0; m < static_cast<std::size_t>(count); ++m) {
    const Level& l = lv[m];
    const double c3 = l.cell * l.cell * l.cell;
    const double finer = total_n - coarser - l.n;
    cost += kLevel;
    // Natives among themselves: half of the 27-cell stencil, 5 column windows per native.
    cost += l.n * (5.0 * kWindow + kTest * 13.5 * (l.n / V) * c3);
    switch (strategy) {
      case Strategy::kRebin:
        cost += kBin * (l.n + finer);
        if (finer > 0.0) cost += l.n * (9.0 * kWindow + kTest * 27.0 * (finer / V) * c3);
        break;
      case Strategy::kSingleInsert:
        cost += kBin * l.n;
        for (std::size_t c = 0; c < m; ++c) {
          // Each native of m queries the coarse cells its box, grown by the coarse reach C/2,
          // touches: an interval of length s + C meets (s + C)/C + 1 cells of edge C on
          // average, so about span^2 columns (a cursor window each, or range loads from a
          // dense table), and every native in span^3 cells is a candidate.
          const double span = (l.cell + lv[c].cell) / lv[c].cell + 1.0;
          const double coarse3 = std::pow(lv[c].cell, 3.0);
          const double cells = span * span * span * coarse3;
          const bool dense = V / coarse3 <= kDenseCellsPerObject * total_n;
          const double reach = dense ? kDenseReach : span * span * kQueryColumn;
          cost += l.n * (kQuery + reach + kQueryTest * (lv[c].n / V) * cells);
        }
        break;
      case Strategy::kBoxing:
        cost += kBin * l.n;
        for (std::size_t c = 0; c < m; ++c) {
          const double cover = std::pow(lv[c].cell / l.cell + 2.0, 3.0);
          cost += lv[c].n * cover * (kBin + kTest * (l.n / V) * c3);
        }
        break;
    }
    coarser += l.n;
  }
  return cost;
}

void cost_model_plan(const SizeHistogram& h, double volume, Strategy strategy, LevelPlan& out) {
  out.thresholds.clear();
  if (h.bins <= 1) return;
  const double s_min = h.lower_edge(0);
  double s_max = 0.0;
  for (int b = 0; b < h.bins; ++b) s_max = std::max(s_max, h.s_max[b]);
  // Candidate threshold lists, snapped to bin edges (so the estimate sees whole bins).
  auto snap = [&](double t) {
    const int b = std::clamp(bin_of(t, h.first_exponent), 1, h.bins - 1);
    return h.lower_edge(b);
  };
  double best = std::numeric_limits<double>::infinity();
  Thresholds best_t;
  auto consider = [&](const Thresholds& t) {
    const double c = estimate_cost(h, t, volume, strategy);
    if (c < best) {
      best = c;
      best_t = t;
    }
  };
  consider(Thresholds{});  // one level
  for (double r : {1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 16.0, 32.0, 64.0}) {
    Thresholds t;
    // Every prefix too: the finest level may do best holding the bulk of the small sizes
    // rather than splitting it (a split makes the bulk query one more level).
    for (double x = s_max / r; x > s_min && t.n < kMaxLevels - 1; x /= r) {
      const double e = snap(x);
      if (t.n == 0 || e < t.back()) {
        t.push(e);
        consider(t);
      }
    }
  }
  // Gaps: a threshold above every run of empty bins at least an octave long.
  Thresholds gaps;
  int empty = 0;
  for (int b = h.bins - 1; b >= 0; --b) {
    if (h.count[b] == 0.0) {
      ++empty;
      continue;
    }
    if (empty >= kHistBinsPerOctave) gaps.push(h.lower_edge(b + 1));
    empty = 0;
  }
  consider(gaps);
  out.thresholds.assign(best_t.t.begin(), best_t.t.begin() + best_t.n);
}

}  // namespace mgcd::detail
