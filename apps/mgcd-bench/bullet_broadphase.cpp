// Bullet's dynamic AABB tree broad phase, as a user would drive it. Compiled only when found.
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "comparators.hpp"

namespace mgcd::bench {

namespace {
using Clock = std::chrono::steady_clock;

btVector3 v(const Vec3& p) { return btVector3(p[0], p[1], p[2]); }

PairList read_pairs(btBroadphaseInterface& bp) {
  btOverlappingPairCache* cache = bp.getOverlappingPairCache();
  const int n = cache->getNumOverlappingPairs();
  btBroadphasePair* arr = cache->getOverlappingPairArrayPtr();
  PairList out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    auto a = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(arr[k].m_pProxy0->m_clientObject));
    auto b = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(arr[k].m_pProxy1->m_clientObject));
    if (a > b) std::swap(a, b);
    out.push_back(Pair{a, b, {0, 0, 0}, 0});
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

std::vector<ComparatorTiming> run_bullet(std::span<const Aabb> boxes, int repeats, double jitter) {
  ComparatorTiming full{"bullet-dbvt", "full detection from scratch: insert all, one update", {}, {}};
  ComparatorTiming incr{"bullet-dbvt-incremental",
                        "incremental: every box moved by a small jitter, one update", {}, {}};
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    btDbvtBroadphase bp;
    std::vector<btBroadphaseProxy*> proxies(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i)
      proxies[i] = bp.createProxy(v(boxes[i].lo), v(boxes[i].hi), BOX_SHAPE_PROXYTYPE,
                                  reinterpret_cast<void*>(static_cast<std::uintptr_t>(i)), 1, -1,
                                  &dispatcher);
    bp.calculateOverlappingPairs(&dispatcher);
    const auto t1 = Clock::now();
    full.seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
    if (r == 0) full.pairs = read_pairs(bp);
    // Incremental: move every box by a tiny amount (what a DEM step does) and update.
    const double d = (r % 2 == 0 ? 1.0 : -1.0) * jitter;
    const auto t2 = Clock::now();
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const Vec3 lo{boxes[i].lo[0] + d, boxes[i].lo[1], boxes[i].lo[2]};
      const Vec3 hi{boxes[i].hi[0] + d, boxes[i].hi[1], boxes[i].hi[2]};
      bp.setAabb(proxies[i], v(lo), v(hi), &dispatcher);
    }
    bp.calculateOverlappingPairs(&dispatcher);
    incr.seconds.push_back(std::chrono::duration<double>(Clock::now() - t2).count());
    if (r == 0) incr.pairs = read_pairs(bp);  // of the moved boxes: counted, not compared
    for (auto* p : proxies) bp.destroyProxy(p, &dispatcher);
  }
  return {std::move(full), std::move(incr)};
}

}  // namespace mgcd::bench
