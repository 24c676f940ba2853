#include "mgcd/core/radix_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "mgcd/core/workloads.hpp"

namespace mgcd {
namespace {

struct Item {
  std::uint64_t key;
  std::uint32_t tag;
};

// n items with keys below 2^bits (tag = index); with ties, every third key's low half cleared
// (ties across the top-digit buckets and inside them).
std::vector<Item> random_items(std::size_t n, int bits, std::uint64_t seed, bool ties = false) {
  workloads::Rng rng(seed);
  const std::uint64_t mask = bits >= 64 ? ~0ull : (1ull << bits) - 1;
  std::vector<Item> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t k = rng.next() & mask;
    if (ties && i % 3 == 0) k &= ~((1ull << (bits / 2)) - 1);
    v[i] = Item{k, static_cast<std::uint32_t>(i)};
  }
  return v;
}

std::vector<Item> stable_sorted(std::vector<Item> v) {
  std::stable_sort(v.begin(), v.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
  return v;
}

// Same keys and same tags in the same order (the tags check stability).
template <class V>
void expect_same_order(const V& got, const std::vector<Item>& expect) {
  ASSERT_EQ(got.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    ASSERT_EQ(got[i].key, expect[i].key) << i;
    ASSERT_EQ(got[i].tag, expect[i].tag) << i;
  }
}

class RadixSortTest : public ::testing::TestWithParam<std::tuple<std::size_t, int>> {};

TEST_P(RadixSortTest, EqualsStableSort) {
  const auto [n, bits] = GetParam();
  std::vector<Item> v = random_items(n, bits, n * 31 + static_cast<std::size_t>(bits));
  const std::vector<Item> expect = stable_sorted(v);
  std::vector<Item> tmp;
  RadixScratch scratch;
  radix_sort(
      v, tmp, bits, [](const Item& x) { return x.key; }, scratch);
  expect_same_order(v, expect);
}

// The second buffer with another allocator type: the buffers cannot swap, so a sort that ends
// in the second one copies the result back (an odd number of passes does, for some widths).
TEST_P(RadixSortTest, OtherAllocatorForScratch) {
  const auto [n, bits] = GetParam();
  std::vector<Item> v = random_items(n, bits, n * 17 + static_cast<std::size_t>(bits));
  const std::vector<Item> expect = stable_sorted(v);
  const Item* const before = v.data();
  std::pmr::vector<Item> tmp;
  RadixScratch scratch;
  radix_sort(
      v, tmp, bits, [](const Item& x) { return x.key; }, scratch);
  EXPECT_EQ(v.data(), before);  // data keeps its own buffer
  expect_same_order(v, expect);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RadixSortTest,
                         ::testing::Combine(::testing::Values(0, 1, 50, 1000, 100000, 300001),
                                            ::testing::Values(1, 5, 11, 23, 40, 64)));

// The top-digit-first variant gives the same stable order (it runs its own path from 2^21
// elements and 22 key bits on; below it falls back to radix_sort).
class RadixSortTopFirstTest : public ::testing::TestWithParam<std::tuple<std::size_t, int>> {};

TEST_P(RadixSortTopFirstTest, EqualsStableSort) {
  const auto [n, bits] = GetParam();
  std::vector<Item> v = random_items(n, bits, n * 7 + static_cast<std::size_t>(bits), true);
  const std::vector<Item> expect = stable_sorted(v);
  std::pmr::vector<Item> tmp;
  RadixScratch scratch;
  radix_sort_top_first(
      v, tmp, bits, [](const Item& x) { return x.key; }, scratch);
  expect_same_order(v, expect);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RadixSortTopFirstTest,
                         ::testing::Combine(::testing::Values(1000, 2100000),
                                            ::testing::Values(11, 23, 34, 64)));

// radix_sort_counted with the first digit's per-block counts made by the caller: the same order.
TEST(RadixSortCounted, EqualsRadixSort) {
  for (const std::size_t n : {65, 1000, 100000, 300001}) {
    for (const int bits : {5, 23, 40}) {
      SCOPED_TRACE(testing::Message() << "n " << n << " bits " << bits);
      std::vector<Item> v = random_items(n, bits, n * 13 + static_cast<std::size_t>(bits));
      const std::vector<Item> expect = stable_sorted(v);
      const std::size_t buckets = std::size_t{1} << radix_digit_bits(n, bits);
      const std::size_t blocks = (n + kRadixBlock - 1) / kRadixBlock;
      RadixScratch counted;
      counted.histogram.assign(blocks * buckets, 0);
      for (std::size_t i = 0; i < n; ++i)
        ++counted.histogram[(i / kRadixBlock) * buckets + (v[i].key & (buckets - 1))];
      std::vector<Item> tmp;
      radix_sort_counted(
          v, tmp, bits, [](const Item& x) { return x.key; }, counted);
      expect_same_order(v, expect);
    }
  }
}

TEST(RadixSort, BitsFor) {
  EXPECT_EQ(bits_for(0), 1);
  EXPECT_EQ(bits_for(2), 1);
  EXPECT_EQ(bits_for(3), 2);
  EXPECT_EQ(bits_for(1024), 10);
  EXPECT_EQ(bits_for(1025), 11);
}

}  // namespace
}  // namespace mgcd
