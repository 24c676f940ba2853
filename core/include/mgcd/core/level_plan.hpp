#pragma once
/// The level plan of the multigrid: which grid level each object is native to.
///
/// Level 0 is the coarsest. Object i with longest side s_i is native to level
/// m = level_of(s_i): the first m with s_i >= thresholds[m], or the last level. Every level's
/// cell edge is then chosen from its own natives (the largest native side, with a margin), so a
/// plan only decides speed, never correctness.

#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/core/detector.hpp"
#include "mgcd/core/geometry.hpp"

namespace mgcd {

struct LevelPlan {
  /// Strictly decreasing lower bounds; levels() == thresholds.size() + 1.
  std::vector<double> thresholds;

  [[nodiscard]] int levels() const noexcept { return static_cast<int>(thresholds.size()) + 1; }
  [[nodiscard]] int level_of(double s) const noexcept {
    return level_of(thresholds.data(), static_cast<int>(thresholds.size()), s);
  }
  /// level_of() over n thresholds t (for loops that keep them in locals).
  [[nodiscard]] static int level_of(const double* t, int n, double s) noexcept {
    // Few levels (<= 64): a linear scan beats a binary search.
    int m = 0;
    while (m < n && s < t[m]) ++m;
    return m;
  }
};

/// Upper bound on levels: 64 covers size ratios up to 2^63 at ratio 2.
inline constexpr int kMaxLevels = 64;

/// Plan from the size range [s_min_positive, s_max] of the input: geometric thresholds
/// s_max / ratio^k down to the smallest positive size, or the explicit thresholds given.
/// Levels left without natives are not removed here (see compact_levels).
[[nodiscard]] LevelPlan make_level_plan(double s_min_positive, double s_max,
                                        const LevelPlanOptions& options);
/// The same, into `out` (reusing its buffer).
void make_level_plan(double s_min_positive, double s_max, const LevelPlanOptions& options,
                     LevelPlan& out);

/// Checks explicit options: ratio > 1, thresholds positive, finite, strictly decreasing, at
/// most kMaxLevels - 1 of them. Returns an empty string when fine, else the problem.
[[nodiscard]] std::string check_level_plan_options(const LevelPlanOptions& options);

}  // namespace mgcd
