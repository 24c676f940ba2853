#include "cut_choice.hpp"

namespace mgcd::dem::detail {

void CutChooser::start_probe() noexcept {
  phase_ = Phase::kSingle;
  seen_ = timed_ = 0;
  sum_ = 0.0;
}

std::size_t CutChooser::pieces(std::size_t most) noexcept {
  if (most <= 1) return 1;
  if (most != most_) {  // first call, or the thread count changed: measure again
    most_ = most;
    start_probe();
  }
  switch (phase_) {
    case Phase::kSingle: return 1;
    case Phase::kSplit: return most_;
    case Phase::kRun: break;
  }
  return use_single_ ? 1 : most_;
}

void CutChooser::record(std::size_t pieces, double seconds, bool rebuilt) noexcept {
  if (most_ <= 1) return;
  if (phase_ == Phase::kRun) {
    if (left_ > 0) --left_;
    if (left_ == 0) start_probe();
    return;
  }
  const std::size_t want = phase_ == Phase::kSingle ? 1 : most_;
  if (pieces != want) return;  // the switch takes effect from the next step on
  ++seen_;
  if (seen_ <= kWarm || rebuilt) return;
  sum_ += seconds;
  if (++timed_ < kTimed) return;
  const double mean = sum_ / static_cast<double>(timed_);
  seen_ = timed_ = 0;
  sum_ = 0.0;
  if (phase_ == Phase::kSingle) {
    single_ = mean;
    phase_ = Phase::kSplit;
    return;
  }
  split_ = mean;
  use_single_ = single_ < split_;
  phase_ = Phase::kRun;
  left_ = kEvery;
}

}  // namespace mgcd::dem::detail
