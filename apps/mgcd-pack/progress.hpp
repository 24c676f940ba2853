#pragma once
// The progress line of a run, printed every output.progress_interval wall seconds:
//   step 12000/300000 (4.0%) t=0.12 s growing KE=1.23e+02 J contacts=12345
//   max_overlap=1.2e-04 m (0.31% R) 2345 steps/s ETA 2m03s
// steps/s is measured over the last interval; the ETA assumes that rate for the rest of the
// run (total_steps; a settled criterion may end it earlier).

#include <chrono>
#include <cstdint>
#include <string>

#include "mgcd/dem/simulation.hpp"

namespace mgcd::apps {

/// "12.3s", "3m05s", "1h02m".
[[nodiscard]] std::string format_duration(double seconds);

class ProgressMeter {
 public:
  using Clock = std::chrono::steady_clock;
  /// interval_s <= 0: never due.
  ProgressMeter(double interval_s, std::uint64_t start_step);
  /// True when a line is due (cheap: one clock read).
  [[nodiscard]] bool due() const;
  /// The line for the simulation's current step; restarts the interval.
  [[nodiscard]] std::string line(const dem::Simulation& sim);

 private:
  double interval_;
  Clock::time_point last_time_;
  std::uint64_t last_step_;
};

}  // namespace mgcd::apps
