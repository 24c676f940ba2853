#pragma once
// Wall-clock phase timing of one detect() call. Internal to mgcd::core.

#include <chrono>

namespace mgcd::detail {

class CallTimer {
 public:
  CallTimer() : start_(Clock::now()), last_(start_) {}
  // Seconds since the previous lap (or the start).
  double lap() {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }
  [[nodiscard]] double total() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_, last_;
};

}  // namespace mgcd::detail
