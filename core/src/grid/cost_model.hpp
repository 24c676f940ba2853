#pragma once
// The automatic level plan: a histogram of the box sizes (4 bins per octave) and an estimate of
// the detection cost of a plan from it (paper Eq. 8 made concrete for this implementation:
// binning, stencil windows and box tests per level), minimised over candidate plans. The plan
// only decides speed, never the pairs found. Internal to mgcd::core.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/core/geometry.hpp"
#include "mgcd/core/level_plan.hpp"

namespace mgcd::detail {

inline constexpr int kHistBinsPerOctave = 4;
// A coarse level of the single insert gets a dense cell table (each query's columns are range
// loads, no cursor) when its grid has at most this many cells per object of the input.
inline constexpr double kDenseCellsPerObject = 2.0;
inline constexpr int kHistMaxBins = 256;

struct SizeHistogram {
  int first_exponent = 0;  // bin b: octave e0 + b/4, quarter b%4 of it (linear in the octave)
  int bins = 0;
  std::array<double, kHistMaxBins> count{};
  std::array<double, kHistMaxBins> s_max{};  // largest size seen in the bin
  double zeros = 0.0;                        // boxes of zero size

  [[nodiscard]] double lower_edge(int b) const;
};

// Bin of a positive normal size: its binary exponent and the top two mantissa bits (4 bins
// per octave), read from the bits (no libm call), counted from the exponent e0. Subnormal sizes
// land in the lowest bins.
static_assert(kHistBinsPerOctave == 4);
// The binary exponent e of s, s in [2^e, 2^(e+1)) (normal s).
[[nodiscard]] inline int exponent_of(double s) {
  return static_cast<int>((std::bit_cast<std::uint64_t>(s) >> 52) & 0x7ff) - 1023;
}
[[nodiscard]] inline int bin_of(double s, int e0) {
  const int sub = static_cast<int>((std::bit_cast<std::uint64_t>(s) >> 50) & 3);
  return (exponent_of(s) - e0) * kHistBinsPerOctave + sub;
}

// Fills the histogram of longest sides; s_min_pos and s_max bound the positive sizes.
void build_histogram(std::span<const Aabb> boxes, double s_min_pos, double s_max, SizeHistogram& h);

// The same histogram counted inside a pass that does not know s_min_pos yet (the level
// assignment's size pass): bins of a fixed window of kHistMaxBins quarter-octaves from the
// exponent `base`; to_histogram() shifts it to start at s_min_pos's exponent and folds the top
// as build_histogram() does. A size outside the window sets `overflow` (then build_histogram).
struct WindowHistogram {
  int base = 0;
  bool overflow = false;
  double zeros = 0.0;
  std::array<double, kHistMaxBins> count{};
  std::array<double, kHistMaxBins> s_max{};

  void add(double s) {
    if (!(s > 0.0)) {
      zeros += 1.0;
      return;
    }
    const int k = bin_of(s, base);
    if (k < 0 || k >= kHistMaxBins) {
      overflow = true;
      return;
    }
    count[static_cast<std::size_t>(k)] += 1.0;
    s_max[static_cast<std::size_t>(k)] = std::max(s_max[static_cast<std::size_t>(k)], s);
  }
  void merge(const WindowHistogram& o) {
    overflow |= o.overflow;
    zeros += o.zeros;
    for (int k = 0; k < kHistMaxBins; ++k) {
      count[static_cast<std::size_t>(k)] += o.count[static_cast<std::size_t>(k)];
      s_max[static_cast<std::size_t>(k)] =
          std::max(s_max[static_cast<std::size_t>(k)], o.s_max[static_cast<std::size_t>(k)]);
    }
  }
  // build_histogram()'s result for the sizes added; false (h untouched) on overflow.
  [[nodiscard]] bool to_histogram(double s_min_pos, double s_max_all, SizeHistogram& h) const;
};

// A window base for sizes near s (positive): 32 octaves below its exponent.
[[nodiscard]] int window_base_for(double s);

enum class Strategy { kRebin, kSingleInsert, kBoxing };

// A plan's thresholds without a heap (the plan is made on every call; warm calls allocate
// nothing).
struct Thresholds {
  std::array<double, kMaxLevels> t{};
  int n = 0;
  void push(double x) {
    if (n < kMaxLevels - 1) t[static_cast<std::size_t>(n++)] = x;
  }
  [[nodiscard]] double back() const { return t[static_cast<std::size_t>(n - 1)]; }
};

// Estimated seconds of a detection with these thresholds (levels without objects cost nothing).
[[nodiscard]] double estimate_cost(const SizeHistogram& h, const Thresholds& thresholds,
                                   double volume, Strategy strategy);

// The cheapest of the candidate plans (geometric ratios 1.5 .. 64 and their prefixes, a single
// level, thresholds in the gaps of the size distribution), thresholds snapped to histogram bin
// edges.
void cost_model_plan(const SizeHistogram& h, double volume, Strategy strategy, LevelPlan& out);

}  // namespace mgcd::detail
