// The pair merge: every worker's pairs concatenated and put in (i, j) order, by a radix sort on i
// and a sort of each run of one i by j (pair_sink.cpp). Compared with std::sort on lists whose
// runs are short, long (a big box with thousands of partners: the run sort's std::sort branch)
// and cross the run pass's fixed blocks, at several thread counts. CI also runs it under
// ThreadSanitizer (the run sort's blocks must share no pair).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "../common/parity_filter.hpp"
#include "grid/pair_sink.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {
namespace {

// Unique (i, j) pairs, i < j < n, in a random order: `big` objects with `partners` each, the
// rest of the `count` pairs spread at random.
PairList random_pairs(std::uint32_t n, std::size_t count, int big, std::uint32_t partners,
                      unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::uint32_t> id(0, n - 1);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ij;
  auto add = [&](std::uint32_t a, std::uint32_t b) {
    if (a != b) ij.emplace_back(std::min(a, b), std::max(a, b));
  };
  for (int k = 0; k < big; ++k) {
    const std::uint32_t a = id(rng);
    for (std::uint32_t p = 0; p < partners; ++p) add(a, id(rng));
  }
  while (ij.size() < count + count / 8 + 16) add(id(rng), id(rng));
  std::sort(ij.begin(), ij.end());
  ij.erase(std::unique(ij.begin(), ij.end()), ij.end());
  std::shuffle(ij.begin(), ij.end(), rng);
  PairList out;
  for (const auto& [a, b] : ij) {
    const auto s = static_cast<std::int8_t>(static_cast<int>(rng() % 3) - 1);
    out.push_back(Pair{a, b, {s, 0, static_cast<std::int8_t>(-s)}, 0});
  }
  return out;
}

PairList merged(const PairList& pairs, std::uint32_t n) {
  PairSink sink;
  WorkerPairs& w = sink.local();
  for (const Pair& p : pairs) {
    // Stored as the scans store them: either order of the ids (the sink stores min, max).
    const int s[3] = {p.shift[0], p.shift[1], p.shift[2]};
    if (p.i % 2 == 0) {
      w.emit(p.i, p.j, s);
    } else {
      const int neg[3] = {-s[0], -s[1], -s[2]};
      w.emit(p.j, p.i, neg);
    }
  }
  PairList out;
  EXPECT_EQ(sink.merge(out, n).candidates, 0u);  // no candidates counted here
  return out;
}

TEST(PairSinkMerge, EqualsStdSortWithShortAndLongRuns) {
  struct Case {
    std::uint32_t n;
    std::size_t count;
    int big;
    std::uint32_t partners;
  };
  // Short runs only; a few runs of thousands (longer than a run block: 32768 pairs); many
  // objects of 17..40 partners (just past the insertion sort's limit); over 2^21 pairs (the
  // radix sort's top-digit path).
  for (const Case& c : {Case{1000, 3000, 0, 0}, Case{200000, 150000, 3, 40000},
                        Case{50000, 100000, 3000, 30}, Case{4000000, 2200000, 2, 5000}}) {
    const PairList pairs = random_pairs(c.n, c.count, c.big, c.partners, 7);
    PairList want = pairs;
    std::sort(want.begin(), want.end());
    for (int t : {1, 4}) {
      par::ThreadLimit limit(t);
      EXPECT_TRUE(merged(pairs, c.n) == want)
          << "n " << c.n << " pairs " << c.count << " threads " << t;
    }
  }
}

// A filtered merge (the filter on fixed blocks of each worker's pairs, in parallel, then the
// kept pairs copied block by block): the filter's pairs in (i, j) order, at 1 and 4 threads, with
// pairs spread over several workers; the counts are those before the filter. CI runs it under
// ThreadSanitizer (the blocks' filter calls and copies must share nothing).
TEST(PairSinkMerge, AFilteredMergeKeepsTheFiltersPairsInOrder) {
  const testing::ParityFilter filter(1);
  const std::uint32_t n = 200000;
  const PairList pairs = random_pairs(n, 150000, 3, 20000, 11);
  PairList want;
  for (const Pair& p : pairs)
    if (filter.kept(p)) want.push_back(p);
  std::sort(want.begin(), want.end());
  for (int t : {1, 4}) {
    par::ThreadLimit limit(t);
    PairSink sink;
    // The scans' way: pairs stored from several tasks (so, with threads, several workers).
    par::parallel_for(0, pairs.size(), 1024, [&](std::size_t b, std::size_t e) {
      WorkerPairs& w = sink.local();
      for (std::size_t q = b; q < e; ++q) {
        const int s[3] = {pairs[q].shift[0], pairs[q].shift[1], pairs[q].shift[2]};
        w.emit(pairs[q].i, pairs[q].j, s);
      }
    });
    PairList out;
    const MergeCounts c = sink.merge(out, n, &filter);
    EXPECT_EQ(c.found, pairs.size()) << t << " threads";
    EXPECT_TRUE(out == want) << t << " threads: " << out.size() << " pairs, want " << want.size();
  }
}

// A list that grows by a few pairs from one merge to the next (a settling bed's candidates,
// build after build) keeps its buffer: the cleared output gets headroom when it must grow, instead
// of a fresh allocation of exactly the new count at every merge.
TEST(PairSinkMerge, AGrowingListKeepsItsBuffer) {
  const PairList pairs = random_pairs(20000, 60000, 0, 0, 3);
  PairSink sink;
  PairList out;
  std::vector<const Pair*> buffers;
  for (std::size_t count = 50000; count <= 50400; count += 100) {
    sink.clear();
    WorkerPairs& w = sink.local();
    for (std::size_t q = 0; q < count; ++q) {
      const int s[3] = {pairs[q].shift[0], pairs[q].shift[1], pairs[q].shift[2]};
      w.emit(pairs[q].i, pairs[q].j, s);
    }
    out.clear();  // as Multigrid::detect hands it over
    sink.merge(out, 20000);
    ASSERT_EQ(out.size(), count);
    EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));
    buffers.push_back(out.data());
  }
  for (std::size_t k = 1; k < buffers.size(); ++k)
    EXPECT_EQ(buffers[k], buffers[0]) << "merge " << k << " moved the output to a new buffer";
}

}  // namespace
}  // namespace mgcd::detail
