#include "cut_choice.hpp"

#include <algorithm>

namespace mgcd::dem::detail {

void CutChooser::start_probe() noexcept {
  phase_ = Phase::kSingle;
  seen_ = timed_ = 0;
}

std::size_t CutChooser::pieces(std::size_t most) noexcept {
  if (most <= 1) return 1;
  if (most != most_) {  // first call, or the thread count changed: measure again
    most_ = most;
    probed_ = false;
    interval_ = kEvery;
    start_probe();
  }
  switch (phase_) {
    case Phase::kSingle:
      return 1;
    case Phase::kSplit:
      return most_;
    case Phase::kRun:
      break;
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
  samples_[timed_] = seconds;
  if (++timed_ < kTimed) return;
  // The median (of an even count: the mean of the middle two): one step that the system stalled
  // (a descheduled thread, a page fault storm) moves a mean of 24 by a twenty-fourth of its
  // stall, and flipped the choice for the next kEvery steps.
  std::sort(samples_.begin(), samples_.end());
  const double median = 0.5 * (samples_[kTimed / 2 - 1] + samples_[kTimed / 2]);
  seen_ = timed_ = 0;
  if (phase_ == Phase::kSingle) {
    single_ = median;
    phase_ = Phase::kSplit;
    return;
  }
  split_ = median;
  const bool single = single_ < split_;
  const bool clear = single ? split_ >= kClear * single_ : single_ >= kClear * split_;
  interval_ = probed_ && single == use_single_ && clear
                  ? std::min(2 * interval_, kEvery * kMostSpread)
                  : kEvery;
  use_single_ = single;
  probed_ = true;
  phase_ = Phase::kRun;
  left_ = interval_;
}

}  // namespace mgcd::dem::detail
