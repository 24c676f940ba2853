#pragma once
/// Load balancing by moving the brick cuts (as LAMMPS's `balance shift` does): at a neighbour
/// build, each rank's seconds of work since the last one (wall time less the time inside
/// collectives, which is mostly waiting for the others) decide where the cuts go, so that a
/// rank on a slower core, or with a denser part of the bed, gets a narrower brick. The state
/// never depends on the cuts (docs/distributed.md "Determinism"), so the clock may decide them.

#include <span>
#include <vector>

namespace mgcd::dist {

struct BalanceOptions {
  bool enabled = true;
  /// Move the cuts only when the busiest rank's seconds exceed the mean by this factor.
  double threshold = 1.05;
  /// The share of the way to the balanced cuts taken at once (damps one interval's noise).
  double step = 0.5;
  /// No brick narrower than this share of the even width.
  double min_share = 0.25;
  /// For tests (a decision that does not depend on the clock): when not empty, rank r's seconds
  /// are taken as test_seconds_per_particle[r] times the particles it owned, not measured.
  std::vector<double> test_seconds_per_particle;
};

/// New cuts of one axis from the measured seconds of its slabs (slab s: the bricks between
/// cuts[s] and cuts[s + 1], all ranks in it summed). Each slab's time is taken as spread evenly
/// over its width; the balanced cut k lies where the cumulative time reaches k / n of the total;
/// each cut moves `step` of the way there, and no slab gets narrower than `min_share` of the
/// even width. The ends stay. No time measured (a total <= 0, or not finite): cuts unchanged.
[[nodiscard]] std::vector<double> balanced_cuts(std::span<const double> cuts,
                                                std::span<const double> seconds, double step,
                                                double min_share);

}  // namespace mgcd::dist
