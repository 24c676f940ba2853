#include "progress.hpp"

#include <fmt/format.h>

#include <cmath>

namespace mgcd::apps {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  if (s < 60.0) return fmt::format("{:.1f}s", s);
  const auto total = static_cast<std::uint64_t>(std::llround(s));
  if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
}

ProgressMeter::ProgressMeter(double interval_s, std::uint64_t start_step)
    : interval_(interval_s), last_time_(Clock::now()), last_step_(start_step) {}

bool ProgressMeter::due() const {
  return interval_ > 0.0 &&
         std::chrono::duration<double>(Clock::now() - last_time_).count() >= interval_;
}

std::string ProgressMeter::line(const dem::Simulation& sim) {
  const Clock::time_point now = Clock::now();
  const double dt = std::chrono::duration<double>(now - last_time_).count();
  const std::uint64_t step = sim.step_count();
  const double rate = dt > 0.0 ? static_cast<double>(step - last_step_) / dt : 0.0;
  last_time_ = now;
  last_step_ = step;
  const std::uint64_t total = sim.params().total_steps;
  const double eta = rate > 0.0 ? static_cast<double>(total - step) / rate : -1.0;
  const dem::StepStats& st = sim.last_step();
  return fmt::format(
      "step {}/{} ({:.1f}%) t={:.4g} s {} KE={:.3e} J contacts={} max_overlap={:.2e} m "
      "({:.2f}% R) {:.0f} steps/s ETA {}",
      step, total, total > 0 ? 100.0 * static_cast<double>(step) / static_cast<double>(total) : 100.0,
      sim.time(), sim.stage() == dem::Stage::kGrowing ? "growing" : "settling",
      st.kinetic_translational + st.kinetic_rotational, st.contacts + st.wall_contacts,
      st.max_overlap, 100.0 * st.max_overlap_ratio, rate, format_duration(eta));
}

}  // namespace mgcd::apps
