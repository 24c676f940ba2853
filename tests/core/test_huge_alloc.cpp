// The allocator of core's big internal buffers (core/src/grid/huge_alloc.hpp). Whether the
// kernel grants huge pages is its choice: only what must hold is asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

#include "grid/huge_alloc.hpp"

namespace mgcd::detail {
namespace {

bool disabled_by_env() {
  const char* off = std::getenv("MGCD_NO_HUGEPAGES");
  return off != nullptr && off[0] != '\0' && std::strcmp(off, "0") != 0;
}

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

struct alignas(64) Line {
  std::uint64_t v[8];
};

TEST(HugeAlloc, EnabledOnLinuxUnlessTurnedOff) {
#if defined(__linux__)
  EXPECT_EQ(huge_pages_enabled(), !disabled_by_env());
#else
  EXPECT_FALSE(huge_pages_enabled());
#endif
}

TEST(HugeAlloc, FootprintRoundsOnlyBigRequestsAndOnlyWhereCheap) {
  EXPECT_EQ(huge_footprint(0), 0u);
  EXPECT_EQ(huge_footprint(100), 100u);
  EXPECT_EQ(huge_footprint(kHugePage - 1), kHugePage - 1);
  if (!huge_pages_enabled()) {
    EXPECT_EQ(huge_footprint(kHugePage + 1), kHugePage + 1);
    return;
  }
  EXPECT_EQ(huge_footprint(kHugePage), kHugePage);
  EXPECT_EQ(huge_footprint(5 * kHugePage - 7), 5 * kHugePage);  // waste 7 bytes: rounded
  // Rounded only when that wastes at most an eighth of the request.
  EXPECT_EQ(huge_footprint(kHugePage + 1), kHugePage + 1);
  EXPECT_EQ(huge_footprint(7 * kHugePage + 1), 7 * kHugePage + 1);          // waste 2 MiB - 1 > 1/8
  EXPECT_EQ(huge_footprint(9 * kHugePage - kHugePage / 2), 9 * kHugePage);  // 1 MiB of 17 MiB
}

TEST(HugeAlloc, BigRequestsAreAlignedToTwoMiB) {
  HugeAlloc<std::uint64_t> a;
  for (std::size_t bytes : {kHugePage, kHugePage + 8, 3 * kHugePage + 4096, 40 * kHugePage}) {
    const std::size_t n = bytes / sizeof(std::uint64_t);
    std::uint64_t* p = a.allocate(n);
    ASSERT_NE(p, nullptr);
    if (huge_pages_enabled()) {
      EXPECT_EQ(address(p) % kHugePage, 0u) << bytes;
    }
    EXPECT_EQ(address(p) % alignof(std::uint64_t), 0u);
    // Touch every page and read it back: after the advice it is ordinary memory either way.
    for (std::size_t k = 0; k < n; k += 512) p[k] = k * 3 + 1;
    p[n - 1] = (n - 1) * 3 + 1;
    for (std::size_t k = 0; k < n; k += 512) ASSERT_EQ(p[k], k * 3 + 1);
    EXPECT_EQ(p[n - 1], (n - 1) * 3 + 1);
    a.deallocate(p, n);
  }
}

TEST(HugeAlloc, SmallRequestsAreOrdinaryAndKeepTheTypesAlignment) {
  HugeAlloc<char> c;
  char* p = c.allocate(1);
  ASSERT_NE(p, nullptr);
  p[0] = 'x';
  c.deallocate(p, 1);
  HugeAlloc<Line> l;  // over-aligned: the aligned operator new, small and big
  for (std::size_t n :
       {std::size_t{1}, std::size_t{3}, std::size_t{1000}, kHugePage / sizeof(Line) + 1}) {
    Line* q = l.allocate(n);
    EXPECT_EQ(address(q) % alignof(Line), 0u) << n;
    q[n - 1].v[7] = 42;
    l.deallocate(q, n);
  }
}

TEST(HugeAlloc, IsAnAllocator) {
  using Traits = std::allocator_traits<HugeAlloc<int>>;
  static_assert(std::is_same_v<Traits::rebind_alloc<double>, HugeAlloc<double>>);
  static_assert(Traits::is_always_equal::value);
  HugeAlloc<int> a;
  HugeAlloc<double> b(a);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a != HugeAlloc<int>{});
}

TEST(HugeVector, GrowsShrinksAndCopiesAcrossTheThreshold) {
  // 4-byte elements: the threshold is crossed at 524,288 of them.
  const std::size_t big = 3 * kHugePage / sizeof(std::uint32_t) + 123;
  HugeVector<std::uint32_t> v;
  for (std::uint32_t k = 0; k < big; ++k) v.push_back(k * 7u);  // small, then big buffers
  ASSERT_EQ(v.size(), big);
  if (huge_pages_enabled()) {
    EXPECT_EQ(address(v.data()) % kHugePage, 0u);
  }
  for (std::uint32_t k = 0; k < big; ++k) ASSERT_EQ(v[k], k * 7u);

  HugeVector<std::uint32_t> copy(v);
  EXPECT_EQ(copy, v);
  HugeVector<std::uint32_t> assigned;
  assigned = v;
  EXPECT_EQ(assigned, v);

  v.resize(1000);  // shrink below the threshold, then give the memory back
  v.shrink_to_fit();
  EXPECT_EQ(v.size(), 1000u);
  for (std::uint32_t k = 0; k < 1000; ++k) ASSERT_EQ(v[k], k * 7u);
  EXPECT_EQ(capacity_bytes(v), v.capacity() * sizeof(std::uint32_t));

  HugeVector<std::uint32_t> moved(std::move(copy));
  EXPECT_EQ(moved.size(), big);
  EXPECT_EQ(moved[big - 1], static_cast<std::uint32_t>((big - 1) * 7u));
  moved.swap(v);
  EXPECT_EQ(v.size(), big);
  EXPECT_EQ(moved.size(), 1000u);
  EXPECT_EQ(capacity_bytes(v), huge_footprint(v.capacity() * sizeof(std::uint32_t)));
  EXPECT_GE(capacity_bytes(v), v.capacity() * sizeof(std::uint32_t));

  std::vector<std::uint32_t> plain(assigned.begin(), assigned.end());
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), assigned.begin(), assigned.end()));
  assigned.clear();
  assigned.shrink_to_fit();
  EXPECT_EQ(assigned.capacity(), 0u);
}

}  // namespace
}  // namespace mgcd::detail
