#pragma once
// One piece or several: chosen by the clock (internal). Splitting a step over T threads pays for
// every cache line the pieces share (the particles of the cross pairs, the cross forces, the
// calls' flags); on a small bed, or on a machine whose cores are far apart (a VM whose vCPUs
// sit on different dies: a line's round trip measured at 450-520 ns on this project's 2-core
// test machine), that can cost more than the second thread gives, and two threads ran slower
// than one. The cut never changes the state, so the choice may follow measured time: every so
// many steps a probe times a few steps on one piece and a few on T pieces, and the run goes on
// with the faster until the next probe.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mgcd::dem::detail {

class CutChooser {
 public:
  /// Steps between the end of one probe and the start of the next ...
  static constexpr std::uint32_t kEvery = 2048;
  /// ... doubled, up to kEvery * kMostSpread, each time a probe finds the same side faster by at
  /// least kClear (a probe's steps on the slower side are the price of looking), and back to
  /// kEvery when a probe changes the choice or finds the two sides close.
  static constexpr std::uint32_t kMostSpread = 8;
  static constexpr double kClear = 1.25;
  /// Steps timed per side of a probe, after kWarm untimed ones (the first steps after a switch
  /// move the data between cores) and leaving out steps with a neighbour build.
  static constexpr std::uint32_t kTimed = 24;
  static constexpr std::uint32_t kWarm = 2;

  /// The piece count for the next step when the threads allow `most` (1 or `most`).
  [[nodiscard]] std::size_t pieces(std::size_t most) noexcept;
  /// The step just made ran on `pieces` pieces in `seconds` (integrate and forces, no build);
  /// `rebuilt`: it had a neighbour build.
  void record(std::size_t pieces, double seconds, bool rebuilt) noexcept;

  /// The last probe's median seconds per step on one piece and on `most` (0 before the first).
  [[nodiscard]] double single_seconds() const noexcept { return single_; }
  [[nodiscard]] double split_seconds() const noexcept { return split_; }
  [[nodiscard]] bool probing() const noexcept { return phase_ != Phase::kRun; }
  /// Steps between the last probe and the next.
  [[nodiscard]] std::uint32_t interval() const noexcept { return interval_; }

 private:
  enum class Phase : std::uint8_t { kSingle, kSplit, kRun };
  void start_probe() noexcept;

  Phase phase_ = Phase::kSingle;
  std::size_t most_ = 0;
  bool use_single_ = false;
  std::uint32_t left_ = 0;                ///< kRun: steps until the next probe.
  std::uint32_t seen_ = 0;                ///< Probe side: steps made on its piece count.
  std::uint32_t timed_ = 0;               ///< Probe side: steps timed.
  std::array<double, kTimed> samples_{};  ///< Probe side: the timed steps' seconds.
  double single_ = 0.0, split_ = 0.0;
  bool probed_ = false;  ///< A probe has ended (use_single_ is its choice).
  std::uint32_t interval_ = kEvery;
};

}  // namespace mgcd::dem::detail
