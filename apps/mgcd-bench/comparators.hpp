#pragma once
// Off-the-shelf broad phases a user could pick instead of mgcd, fed the same boxes and timed as
// that user would run them. Built only when CMake finds them (Debian libbullet-dev,
// libcgal-dev); each returns the pairs sorted like mgcd's, so the sets can be compared.

#include <span>
#include <string>
#include <vector>

#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"

namespace mgcd::bench {

struct ComparatorTiming {
  std::string method;
  std::string note;
  std::vector<double> seconds;  // one per repeat
  PairList pairs;               // sorted by (i, j)
};

#if MGCD_BENCH_HAVE_BULLET
/// btDbvtBroadphase: insert every box, one calculateOverlappingPairs, read the pair cache
/// ("full"); then, on the same broadphase, every box moved by `jitter` and one update
/// ("incremental"), timed separately. Bullet's double-precision build.
std::vector<ComparatorTiming> run_bullet(std::span<const Aabb> boxes, int repeats, double jitter);
#endif

#if MGCD_BENCH_HAVE_CGAL
/// CGAL::box_self_intersection_d, closed boxes, at the default cutoff (10) and at the best
/// cutoff of a sweep (the sweep itself is untimed; the best cutoff is then timed `repeats`
/// times).
std::vector<ComparatorTiming> run_cgal(std::span<const Aabb> boxes, int repeats);
#endif

}  // namespace mgcd::bench
