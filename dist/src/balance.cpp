#include "mgcd/dist/balance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mgcd::dist {

std::vector<double> balanced_cuts(std::span<const double> cuts, std::span<const double> seconds,
                                  double step, double min_share) {
  const std::size_t n = seconds.size();
  if (cuts.size() != n + 1 || n == 0)
    throw std::invalid_argument("balanced_cuts: one more cut than slabs");
  std::vector<double> out(cuts.begin(), cuts.end());
  double total = 0.0;
  for (double s : seconds) total += std::max(0.0, s);
  if (n == 1 || !(total > 0.0) || !std::isfinite(total)) return out;
  // The balanced cuts: where the cumulative time, linear within each slab, reaches k / n.
  std::vector<double> ideal(n + 1);
  ideal.front() = cuts.front();
  ideal.back() = cuts.back();
  std::size_t s = 0;
  double before = 0.0;  // the time of slabs [0, s)
  for (std::size_t k = 1; k < n; ++k) {
    const double target = total * static_cast<double>(k) / static_cast<double>(n);
    while (s + 1 < n && before + std::max(0.0, seconds[s]) < target) {
      before += std::max(0.0, seconds[s]);
      ++s;
    }
    const double t = std::max(0.0, seconds[s]);
    const double f = t > 0.0 ? std::clamp((target - before) / t, 0.0, 1.0) : 0.0;
    ideal[k] = cuts[s] + f * (cuts[s + 1] - cuts[s]);
  }
  for (std::size_t k = 1; k < n; ++k) out[k] = cuts[k] + step * (ideal[k] - cuts[k]);
  // No slab narrower than min_share of the even width: pushed up from the left, then down from
  // the right (feasible for min_share <= 1).
  const double min_w = min_share * (cuts.back() - cuts.front()) / static_cast<double>(n);
  for (std::size_t k = 1; k < n; ++k) out[k] = std::max(out[k], out[k - 1] + min_w);
  for (std::size_t k = n - 1; k >= 1; --k) out[k] = std::min(out[k], out[k + 1] - min_w);
  return out;
}

}  // namespace mgcd::dist
