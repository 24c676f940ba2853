#include "creep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace mgcd::apps {

namespace {

// Column k (0-based) of a comma-separated row.
std::string_view column(std::string_view row, int k) {
  for (int c = 0; c < k; ++c) {
    const std::size_t comma = row.find(',');
    if (comma == std::string_view::npos)
      throw std::invalid_argument(fmt::format("history row has fewer than {} columns", k + 1));
    row.remove_prefix(comma + 1);
  }
  return row.substr(0, row.find(','));
}

template <class T>
T number(std::string_view text, const char* what) {
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size())
    throw std::invalid_argument(fmt::format("history row: {} '{}' is not a number", what, text));
  return v;
}

}  // namespace

HistorySample parse_history_sample(std::string_view row) {
  HistorySample s;
  s.step = number<std::uint64_t>(column(row, 0), "step");
  s.settling = column(row, 2) == "settling";
  s.kinetic_translational = number<double>(column(row, 4), "kinetic_translational");
  s.packing_density = number<double>(column(row, 10), "packing_density");
  return s;
}

std::optional<std::string> creep_settled(const std::vector<HistorySample>& rows,
                                         const io::CreepRule& rule, const CreepContext& ctx) {
  if (!rule.on() || rows.empty() || ctx.particles == 0 || ctx.history_interval == 0)
    return std::nullopt;
  const HistorySample& last = rows.back();
  const std::uint64_t s = last.step;
  if (!last.settling || s < ctx.growing_steps + ctx.settle_min_steps) return std::nullopt;
  // The window [s (1 - window), s], in whole steps; its rows must cover it from its start.
  const auto start = static_cast<std::uint64_t>(
      std::ceil(static_cast<double>(s) * (1.0 - rule.window)));
  const auto first = std::lower_bound(
      rows.begin(), rows.end(), start,
      [](const HistorySample& r, std::uint64_t step) { return r.step < step; });
  if (first == rows.end() || first->step > start + ctx.history_interval) return std::nullopt;
  if (rows.end() - first < 3) return std::nullopt;
  double lo = first->packing_density, hi = lo;
  for (auto r = first; r != rows.end(); ++r) {
    if (!r->settling || !(r->packing_density > 0.0)) return std::nullopt;
    lo = std::min(lo, r->packing_density);
    hi = std::max(hi, r->packing_density);
  }
  if (!(hi - lo < rule.phi_change)) return std::nullopt;
  const double ke = last.kinetic_translational / static_cast<double>(ctx.particles);
  if (rule.ke_per_particle > 0.0 && !(ke < rule.ke_per_particle)) return std::nullopt;
  std::string msg = fmt::format(
      "stopped creeping at step {}: packing density {:.6f}, within {:.6f} < creep_phi_change = "
      "{:g} over steps {} .. {} (the last {:g} % of the run)",
      s, last.packing_density, hi - lo, rule.phi_change, first->step, s, 100.0 * rule.window);
  if (rule.ke_per_particle > 0.0)
    msg += fmt::format(
        ", translational kinetic energy per particle {:.3g} J < creep_ke_per_particle = {:g} J",
        ke, rule.ke_per_particle);
  return msg;
}

}  // namespace mgcd::apps
