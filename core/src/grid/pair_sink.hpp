#pragma once
// Per-worker pair buffers and their deterministic merge: concatenate, then radix-sort by (i, j).
// Internal to mgcd::core.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "grid/huge_alloc.hpp"
#include "mgcd/core/pair.hpp"
#include "mgcd/core/pair_filter.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/radix_sort.hpp"

namespace mgcd::detail {

// Stores the pair (a, b) as (min, max), with b's image shift s (negated when swapped), at
// buf[count]; keeps it iff `keep`: no branch on the test (about a third of the candidates overlap,
// a branch on it mispredicts).
inline void store_pair(Pair* buf, std::size_t& count, bool keep, std::uint32_t a, std::uint32_t b,
                       const int* s) {
  const std::uint32_t flip = (a ^ b) & (0u - static_cast<std::uint32_t>(b < a));
  const int sign = 1 - 2 * static_cast<int>(b < a);
  buf[count] = Pair{a ^ flip,
                    b ^ flip,
                    {static_cast<std::int8_t>(sign * s[0]), static_cast<std::int8_t>(sign * s[1]),
                     static_cast<std::int8_t>(sign * s[2])},
                    0};
  count += keep ? 1 : 0;
}
// store_pair() for open axes (no shift). min and max by masks: the compiler may branch on a
// ternary, and a < b is a coin toss.
inline void store_pair_open(Pair* buf, std::size_t& count, bool keep, std::uint32_t a,
                            std::uint32_t b) {
  const std::uint32_t flip = (a ^ b) & (0u - static_cast<std::uint32_t>(b < a));
  buf[count] = Pair{a ^ flip, b ^ flip, {0, 0, 0}, 0};
  count += keep ? 1 : 0;
}

// A worker's pairs: [0, count) of buf. The buffer is kept sized (never shrunk), so a scan can
// store a tested pair unconditionally and keep it by advancing count by the test's verdict:
// no branch on the test (about a third of the candidates overlap, a branch on it mispredicts).
struct WorkerPairs {
  HugeUninitVector<Pair> buf;
  std::size_t count = 0;
  std::uint64_t candidates = 0;

  // Room for k more pairs after count.
  void reserve_more(std::size_t k) {
    if (count + k > buf.size()) [[unlikely]]
      buf.resize(std::max({count + k, 2 * buf.size(), std::size_t{4096}}));
  }
  // Stores the pair (a, b) with b's image shift s at count and keeps it iff `keep`; needs room
  // for one (reserve_more). a, b: object ids; s: shift of b's image that overlaps a.
  void put(bool keep, std::uint32_t a, std::uint32_t b, const int* s) {
    store_pair(buf.data(), count, keep, a, b, s);
  }
  // put() for open axes (no shift).
  void put_open(bool keep, std::uint32_t a, std::uint32_t b) {
    store_pair_open(buf.data(), count, keep, a, b);
  }
  void emit(std::uint32_t a, std::uint32_t b, const int* s) {
    reserve_more(1);
    put(true, a, b, s);
  }
};

// A worker's pair buffer held in locals for one tight loop (after reserve_more for all of it):
// a Pair holds int8 members, so a store of one may alias anything, and put() through
// WorkerPairs& made the compiler store and reload `count` and the buffer pointer on every
// candidate (a chain through memory). commit() writes the count back.
struct PairWriter {
  Pair* buf;
  std::size_t count;
  explicit PairWriter(WorkerPairs& w) : buf(w.buf.data()), count(w.count) {}
  void put(bool keep, std::uint32_t a, std::uint32_t b, const int* s) {
    store_pair(buf, count, keep, a, b, s);
  }
  void put_open(bool keep, std::uint32_t a, std::uint32_t b) {
    store_pair_open(buf, count, keep, a, b);
  }
  void commit(WorkerPairs& w) const { w.count = count; }
};

// What a merge counted: box-box tests, and the overlapping pairs the workers found (before any
// filter).
struct MergeCounts {
  std::uint64_t candidates = 0;
  std::size_t found = 0;
};

class PairSink {
 public:
  void clear() {
    workers_.for_each([](WorkerPairs& w) {
      w.count = 0;
      w.candidates = 0;
    });
  }
  [[nodiscard]] WorkerPairs& local() { return workers_.local(); }
  // Pairs held by all workers (call between scans, not during one).
  [[nodiscard]] std::size_t count() const {
    std::size_t n = 0;
    workers_.for_each([&](const WorkerPairs& w) { n += w.count; });
    return n;
  }

  // Gathers every worker's pairs into out, sorted by (i, j): all of them, or with a filter
  // those it keeps (run on fixed blocks of each worker's pairs in parallel, before the sort).
  MergeCounts merge(PairList& out, std::size_t n_boxes, const PairFilter* filter = nullptr);

  [[nodiscard]] std::size_t bytes() const;

 private:
  par::WorkerLocal<WorkerPairs> workers_;
  HugeUninitVector<Pair> tmp_;
  RadixScratch radix_;
  std::vector<std::size_t> run_bounds_;  // the run sort's owned ranges, 2 per block
  // A filtered merge's blocks: a worker's pairs [begin, begin + kept) after the filter ran on
  // [begin, end); at: where the kept ones go in the output.
  struct Block {
    Pair* begin;
    std::size_t size, kept, at;
  };
  std::vector<Block> blocks_;
};

}  // namespace mgcd::detail
