// The automatic cut's chooser (dem/src/cut_choice.hpp): it probes one piece and then all
// threads' pieces, keeps the faster until the next probe, leaves build steps and the first
// steps after a switch out of its timing, takes each side's median (one stalled step does not
// flip it), and probes again when the thread count changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <functional>

#include "cut_choice.hpp"

namespace mgcd::dem {
namespace {

using detail::CutChooser;

// Steps `n` times: asks for the pieces, "runs" the step at cost(pieces) seconds, records it.
void run(CutChooser& c, std::size_t most, int n, const std::function<double(std::size_t)>& cost,
         bool rebuilt = false) {
  for (int s = 0; s < n; ++s) {
    const std::size_t p = c.pieces(most);
    c.record(p, cost(p), rebuilt);
  }
}

constexpr int kProbe = 2 * (CutChooser::kWarm + CutChooser::kTimed);

TEST(CutChoice, OneThreadIsAlwaysOnePiece) {
  CutChooser c;
  for (int s = 0; s < 100; ++s) {
    ASSERT_EQ(c.pieces(1), 1u);
    c.record(1, 1.0, false);
  }
}

TEST(CutChoice, KeepsTheFasterSideUntilTheNextProbe) {
  for (const bool split_faster : {true, false}) {
    CutChooser c;
    const auto cost = [&](std::size_t p) { return (p > 1) == split_faster ? 1.0 : 2.0; };
    EXPECT_EQ(c.pieces(4), 1u);  // the probe starts on one piece
    run(c, 4, kProbe, cost);
    EXPECT_FALSE(c.probing());
    EXPECT_DOUBLE_EQ(c.single_seconds(), split_faster ? 2.0 : 1.0);
    EXPECT_DOUBLE_EQ(c.split_seconds(), split_faster ? 1.0 : 2.0);
    const std::size_t chosen = split_faster ? 4u : 1u;
    for (std::uint32_t s = 0; s + 1 < CutChooser::kEvery; ++s) {
      ASSERT_EQ(c.pieces(4), chosen) << s;
      c.record(chosen, cost(chosen), false);
    }
    // The machine changed its mind: the next probe follows it.
    const auto flipped = [&](std::size_t p) { return (p > 1) == split_faster ? 3.0 : 1.0; };
    run(c, 4, 1 + kProbe, flipped);
    EXPECT_EQ(c.pieces(4), split_faster ? 1u : 4u);
  }
}

// A choice that probes keep confirming by a clear margin is probed less and less often (up to
// kMostSpread times kEvery steps apart); a close call or a changed choice probes at kEvery again.
TEST(CutChoice, AClearChoiceConfirmedIsProbedLessOften) {
  CutChooser c;
  const auto clear = [](std::size_t p) { return p > 1 ? 1.0 : 2.0; };
  run(c, 2, kProbe, clear);
  EXPECT_EQ(c.interval(), CutChooser::kEvery) << "a first probe confirms nothing";
  std::uint32_t want = CutChooser::kEvery;
  for (int k = 0; k < 5; ++k) {
    // The steps until the next probe run on the chosen side, then the probe.
    for (std::uint32_t s = 0; s < c.interval(); ++s) {
      ASSERT_FALSE(c.probing()) << "probed early, after " << s << " of " << c.interval();
      ASSERT_EQ(c.pieces(2), 2u);
      c.record(2, 1.0, false);
    }
    EXPECT_TRUE(c.probing());
    run(c, 2, kProbe, clear);
    want = std::min(2 * want, CutChooser::kEvery * CutChooser::kMostSpread);
    EXPECT_EQ(c.interval(), want) << "probe " << k;
  }
  // Close: 1.0 against 1.2 is under kClear.
  for (std::uint32_t s = 0; s < c.interval(); ++s) c.record(c.pieces(2), 1.0, false);
  run(c, 2, kProbe, [](std::size_t p) { return p > 1 ? 1.0 : 1.2; });
  EXPECT_EQ(c.pieces(2), 2u);
  EXPECT_EQ(c.interval(), CutChooser::kEvery);
  // A clear flip starts again from kEvery too.
  run(c, 2, static_cast<int>(CutChooser::kEvery), clear);
  run(c, 2, kProbe, [](std::size_t p) { return p > 1 ? 2.0 : 1.0; });
  EXPECT_EQ(c.pieces(2), 1u);
  EXPECT_EQ(c.interval(), CutChooser::kEvery);
}

TEST(CutChoice, BuildStepsAndWarmUpStepsAreNotTimed) {
  CutChooser c;
  // Build steps would make the split side look slow; they are left out.
  for (int s = 0; s < 200 && c.probing(); ++s) {
    const std::size_t p = c.pieces(2);
    const bool build = s % 3 == 0;
    c.record(p, build ? 100.0 : (p > 1 ? 1.0 : 2.0), build);
  }
  EXPECT_FALSE(c.probing());
  EXPECT_DOUBLE_EQ(c.single_seconds(), 2.0);
  EXPECT_DOUBLE_EQ(c.split_seconds(), 1.0);
  EXPECT_EQ(c.pieces(2), 2u);
  // A step that still ran on the old piece count (the switch comes with the next cut) is not
  // counted for the new side.
  CutChooser d;
  run(d, 2, CutChooser::kWarm + CutChooser::kTimed, [](std::size_t) { return 1.0; });
  EXPECT_EQ(d.pieces(2), 2u);
  d.record(1, 50.0, false);
  run(d, 2, CutChooser::kWarm + CutChooser::kTimed, [](std::size_t) { return 1.0; });
  EXPECT_FALSE(d.probing());
  EXPECT_DOUBLE_EQ(d.split_seconds(), 1.0);
}

TEST(CutChoice, OneStalledStepDoesNotFlipTheChoice) {
  // Split is faster (1 against 2), but one timed split step stalls for 30: a mean of the 24
  // timed steps would read 2.2 and pick one piece; the median keeps the split.
  CutChooser c;
  int split_seen = 0;
  for (int s = 0; s < 200 && c.probing(); ++s) {
    const std::size_t p = c.pieces(2);
    double cost = p > 1 ? 1.0 : 2.0;
    if (p > 1 && ++split_seen == CutChooser::kWarm + 5) cost = 30.0;
    c.record(p, cost, false);
  }
  EXPECT_FALSE(c.probing());
  EXPECT_DOUBLE_EQ(c.split_seconds(), 1.0);
  EXPECT_EQ(c.pieces(2), 2u);
}

TEST(CutChoice, ANewThreadCountProbesAgain) {
  CutChooser c;
  run(c, 2, kProbe, [](std::size_t p) { return p > 1 ? 1.0 : 2.0; });
  ASSERT_FALSE(c.probing());
  EXPECT_EQ(c.pieces(8), 1u);
  EXPECT_TRUE(c.probing());
}

}  // namespace
}  // namespace mgcd::dem
