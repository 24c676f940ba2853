// CGAL's box intersection (Zomorodian & Edelsbrunner's streamed segment tree), closed boxes.
// Compiled only when found.
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>

#include "comparators.hpp"

namespace mgcd::bench {

namespace {
using Clock = std::chrono::steady_clock;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t,
                                                      CGAL::Box_intersection_d::ID_EXPLICIT>;

// One full detection at `cutoff`: build the CGAL boxes, intersect, collect the pairs.
double once(std::span<const Aabb> boxes, std::ptrdiff_t cutoff, PairList* out) {
  const auto t0 = Clock::now();
  std::vector<Box> v;
  v.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    double lo[3] = {boxes[i].lo[0], boxes[i].lo[1], boxes[i].lo[2]};
    double hi[3] = {boxes[i].hi[0], boxes[i].hi[1], boxes[i].hi[2]};
    v.emplace_back(lo, hi, static_cast<std::uint32_t>(i));
  }
  PairList pairs;
  CGAL::box_self_intersection_d(
      v.begin(), v.end(),
      [&](const Box& a, const Box& b) {
        std::uint32_t i = a.info(), j = b.info();
        if (i > j) std::swap(i, j);
        pairs.push_back(Pair{i, j, {0, 0, 0}, 0});
      },
      cutoff, CGAL::Box_intersection_d::CLOSED);
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (out != nullptr) {
    std::sort(pairs.begin(), pairs.end());
    *out = std::move(pairs);
  }
  return s;
}
}  // namespace

std::vector<ComparatorTiming> run_cgal(std::span<const Aabb> boxes, int repeats) {
  ComparatorTiming def{"cgal-box-d", "full detection, default cutoff 10", {}, {}};
  for (int r = 0; r < repeats; ++r) def.seconds.push_back(once(boxes, 10, r == 0 ? &def.pairs : nullptr));
  // Sweep the cutoff (untimed), then time the best.
  std::ptrdiff_t best = 10;
  double best_s = std::numeric_limits<double>::infinity();
  for (std::ptrdiff_t c : {30, 100, 300, 1000, 3000, 10000}) {
    const double s = once(boxes, c, nullptr);
    if (s < best_s) {
      best_s = s;
      best = c;
    }
  }
  if (def.seconds.front() < best_s) best = 10;
  ComparatorTiming tuned{"cgal-box-d-best", "full detection, best cutoff of a sweep: " + std::to_string(best), {}, {}};
  for (int r = 0; r < repeats; ++r)
    tuned.seconds.push_back(once(boxes, best, r == 0 ? &tuned.pairs : nullptr));
  return {std::move(def), std::move(tuned)};
}

}  // namespace mgcd::bench
