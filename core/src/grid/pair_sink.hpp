#pragma once
// Per-worker pair buffers and their deterministic merge: concatenate, then radix-sort by (i, j).
// Internal to mgcd::core.

#include <cstdint>
#include <vector>

#include "mgcd/core/pair.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/radix_sort.hpp"

namespace mgcd::detail {

struct WorkerPairs {
  std::vector<Pair> pairs;
  std::uint64_t candidates = 0;

  // a, b: object ids; s: shift of b's image that overlaps a.
  void emit(std::uint32_t a, std::uint32_t b, const int* s) {
    if (a < b) {
      pairs.push_back(Pair{a, b,
                           {static_cast<std::int8_t>(s[0]), static_cast<std::int8_t>(s[1]),
                            static_cast<std::int8_t>(s[2])},
                           0});
    } else {
      pairs.push_back(Pair{b, a,
                           {static_cast<std::int8_t>(-s[0]), static_cast<std::int8_t>(-s[1]),
                            static_cast<std::int8_t>(-s[2])},
                           0});
    }
  }
};

class PairSink {
 public:
  void clear() {
    workers_.for_each([](WorkerPairs& w) {
      w.pairs.clear();
      w.candidates = 0;
    });
  }
  [[nodiscard]] WorkerPairs& local() { return workers_.local(); }

  // Gathers every worker's pairs into out, sorted by (i, j); returns the candidate count.
  std::uint64_t merge(PairList& out, std::size_t n_boxes);

  [[nodiscard]] std::size_t bytes() const;

 private:
  par::WorkerLocal<WorkerPairs> workers_;
  std::vector<Pair> tmp_;
  RadixScratch radix_;
};

}  // namespace mgcd::detail
