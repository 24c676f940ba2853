#include "mgcd/core/level_plan.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

namespace mgcd {

std::string check_level_plan_options(const LevelPlanOptions& o) {
  if (o.thresholds.empty()) {
    if (!(o.ratio > 1.0) || !std::isfinite(o.ratio))
      return fmt::format("level ratio must be a finite number > 1 (got {})", o.ratio);
    return {};
  }
  if (o.thresholds.size() >= static_cast<std::size_t>(kMaxLevels))
    return fmt::format("at most {} level thresholds (got {})", kMaxLevels - 1,
                       o.thresholds.size());
  for (std::size_t k = 0; k < o.thresholds.size(); ++k) {
    const double t = o.thresholds[k];
    if (!std::isfinite(t) || !(t > 0.0))
      return fmt::format("level threshold {} must be finite and > 0 (got {})", k, t);
    if (k > 0 && !(t < o.thresholds[k - 1]))
      return fmt::format("level thresholds must decrease strictly (threshold {} = {} after {})",
                         k, t, o.thresholds[k - 1]);
  }
  return {};
}

LevelPlan make_level_plan(double s_min_positive, double s_max, const LevelPlanOptions& o) {
  LevelPlan plan;
  make_level_plan(s_min_positive, s_max, o, plan);
  return plan;
}

void make_level_plan(double s_min_positive, double s_max, const LevelPlanOptions& o,
                     LevelPlan& plan) {
  plan.thresholds.clear();
  if (!o.thresholds.empty()) {
    plan.thresholds.assign(o.thresholds.begin(), o.thresholds.end());
    return;
  }
  if (!(s_max > 0.0) || !(s_min_positive > 0.0)) return;  // all points: one level
  double t = s_max / o.ratio;
  while (t > s_min_positive && static_cast<int>(plan.thresholds.size()) < kMaxLevels - 1) {
    plan.thresholds.push_back(t);
    t /= o.ratio;
  }
  // The finest level takes every object below the last threshold, zero-size boxes included.
}

}  // namespace mgcd
