#pragma once
/// Errors of the core become values (STYLE habit 10): detectors return a Status, never throw on
/// bad input, never crash, never hang. Apps turn a failed Status into a one-line message.

#include <cstddef>
#include <string>
#include <utility>

namespace mgcd {

enum class StatusCode {
  kOk = 0,
  kInvalidBox,        ///< NaN/inf coordinate, or lo > hi on some axis. `index` is the first one.
  kBoxTooLarge,       ///< A box is not shorter than half the period on a periodic axis.
  kShiftOverflow,     ///< A box lies more than 127 periods outside a periodic domain.
  kInvalidDomain,     ///< A periodic axis with hi <= lo or non-finite bounds.
  kTooManyBoxes,      ///< More than 2^32 - 1 boxes (pair indices are 32-bit).
  kInvalidOptions,    ///< Detector options out of range (e.g. a level plan that is not decreasing).
  kResourceLimit,     ///< The method would need more memory than it is allowed (boxing entries).
};

struct [[nodiscard]] Status {
  StatusCode code = StatusCode::kOk;
  std::string message;          ///< Names the problem and, where one applies, the box index.
  std::size_t index = 0;        ///< The first offending box, where one applies.

  [[nodiscard]] bool ok() const noexcept { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
  static Status Error(StatusCode c, std::string msg, std::size_t idx = 0) {
    return Status{c, std::move(msg), idx};
  }
};

}  // namespace mgcd
