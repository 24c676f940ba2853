// Warm calls allocate nothing: every scratch buffer of a detector is reused.
// Counts global operator new calls (plain and aligned), so this test is an executable of its own.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../common/parity_filter.hpp"
#include "mgcd/core/detector.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/workloads.hpp"

namespace {
std::atomic<long> g_news{0};
}

void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
// The aligned forms too: over-aligned slots and the 2 MiB-aligned big buffers come from them.
void* operator new(std::size_t n, std::align_val_t al) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a + (n == 0 ? a : 0))) return p;
  throw std::bad_alloc();
}
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace mgcd {
namespace {

TEST(WarmCalls, AllocateNothing) {
  // One thread: with more, a worker that joins late would create its buffer on a later call.
  par::ThreadLimit one(1);
  auto w = workloads::scatter(workloads::power_law(30000, 1.0, 30.0, 3.0, 4), 0.2, 4,
                              {true, true, false});
  for (Method m : {Method::kMultigrid, Method::kMultigridSingleInsert, Method::kSingleGrid,
                   Method::kMultilevelBoxing}) {
    for (CellStorage storage : {CellStorage::kSorted, CellStorage::kHash}) {
      DetectorOptions opt;
      opt.storage = storage;
      auto det = make_detector(m, opt);
      PairList out;
      ASSERT_TRUE(det->detect(w.boxes, w.domain, out).ok());
      ASSERT_TRUE(det->detect(w.boxes, w.domain, out).ok());
      const long before = g_news.load();
      ASSERT_TRUE(det->detect(w.boxes, w.domain, out).ok());
      EXPECT_EQ(g_news.load() - before, 0) << method_name(m) << " allocated on a warm call";
      EXPECT_GT(out.size(), 0u);
    }
  }
}

// Multigrid's filtered merge (single insert: the filter before the merge) reuses its block list.
TEST(WarmCalls, FilteredCallsAllocateNothing) {
  par::ThreadLimit one(1);
  auto w = workloads::scatter(workloads::power_law(30000, 1.0, 30.0, 3.0, 4), 0.2, 4,
                              {true, true, false});
  const testing::ParityFilter filter(0);
  auto det = make_detector(Method::kMultigridSingleInsert);
  PairList out;
  ASSERT_TRUE(det->detect_filtered(w.boxes, w.domain, filter, out).ok());
  ASSERT_TRUE(det->detect_filtered(w.boxes, w.domain, filter, out).ok());
  const long before = g_news.load();
  ASSERT_TRUE(det->detect_filtered(w.boxes, w.domain, filter, out).ok());
  EXPECT_EQ(g_news.load() - before, 0) << "a warm filtered call allocated";
  EXPECT_GT(out.size(), 0u);
}

}  // namespace
}  // namespace mgcd
