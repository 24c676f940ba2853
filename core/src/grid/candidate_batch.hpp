#pragma once
// Branch-free pieces of the sorted-storage scans: counted cursor steps over the packed keys, and
// a batch of candidate pairs gathered without a branch per stencil window (or per query column)
// and tested in one long loop. At the occupancies of real inputs most windows hold zero or one
// slot: a loop per window, or per anchor, mispredicts on most of them. Internal to mgcd::core.

#include <algorithm>
#include <cstdint>

#include "grid/cell_grid.hpp"
#include "grid/overlap.hpp"
#include "grid/pair_sink.hpp"

namespace mgcd::detail {

// First index >= c whose key is >= k, over keys padded as CellGrid::keys (n real ones). The
// cursors of consecutive anchors move a step or two: the step is counted over the next keys
// without a branch, four and then four more; a longer jump (a new row, the end of a face
// segment) gallops, then halves without branches.
inline std::size_t count_below(const std::uint64_t* K, std::uint64_t k) {
  return std::size_t{K[0] < k} + std::size_t{K[1] < k} + std::size_t{K[2] < k} +
         std::size_t{K[3] < k};
}
inline std::size_t advance_key(const std::uint64_t* K, std::size_t n, std::size_t c,
                               std::uint64_t k) {
  std::size_t step = count_below(K + c, k);
  c += step;
  if (step == 4) [[unlikely]] {
    step = count_below(K + c, k);
    c += step;
    if (step == 4) {
      std::size_t lo = c, gap = 8;  // K[lo - 1] < k
      while (lo + gap < n && K[lo + gap] < k) {
        lo += gap + 1;
        gap <<= 1;
      }
      // The answer lies in [lo, lo + gap] (K[n] is kKeyEnd >= k): branch-free halving.
      std::size_t len = std::min(gap, n - lo) + 1;
      const std::uint64_t* base = K + lo;
      while (len > 1) {
        const std::size_t half = len / 2;
        base += (base[half - 1] < k) ? half : 0;
        len -= half;
      }
      c = static_cast<std::size_t>(base - K);
    }
  }
  return c;
}

// Candidate pairs (anchor slot of A, slot of B) of interior anchors, gathered without a branch
// per stencil window and tested in batches. Most windows hold zero or one slot, so a loop per
// window, or per anchor, would mispredict on most of them; a batch loop runs hundreds of times.
template <bool Periodic>
struct CandidateBatch {
  static constexpr unsigned kCap = 1024;
  // Room kept for one anchor's windows (take: three entries stored unconditionally, at most ten
  // calls) or one query's columns (take_range: two, at most nine calls).
  static constexpr unsigned kSlack = 96;
  // The test loop prefetches the candidate slot kAhead entries on: the candidates lie in the
  // neighbour columns, whose slots are first read there (a miss to memory beyond ~1e5 objects:
  // at 1e6 monosize the loop waited on that load for 78 % of its time; the prefetch took the
  // scan from 62 to 41 ns/object, warm, paired runs). Past n the entries are stale candidates
  // of the same grid (or 0): harmless addresses.
  static constexpr unsigned kAhead = 32;
  std::uint64_t at[kCap + kAhead] = {};  // anchor << 32 | candidate
  unsigned n = 0;
  // Periodic: do the pairs' shifts (the members' wrap differences) need computing? Not when no
  // member of either grid is wrapped: the shift is zero and the open test gives the same verdict
  // (b.hi + 0.0 compares as b.hi) and the same pair.
  bool shifted = Periodic;

  // Before an anchor's windows: test the batch if it may not hold them.
  void make_room(const CellGrid& A, const CellGrid& B, const double* period, WorkerPairs& out) {
    if (n > kCap - kSlack) [[unlikely]]
      test(A, B, period, out);
  }
  // Appends (a, b) for the slots b from c on whose key is <= khi (the keys from c on are >= the
  // window's low key). At most ten calls per make_room().
  void take(const CellGrid& A, const CellGrid& B, const double* period, WorkerPairs& out,
            std::uint64_t a, const std::uint64_t* K, std::size_t c, std::uint64_t khi) {
    unsigned m = n;
    const unsigned t =
        unsigned{K[c] <= khi} + unsigned{K[c + 1] <= khi} + unsigned{K[c + 2] <= khi};
    const std::uint64_t e = (a << 32) | c;
    std::uint64_t* p = at + m;
    p[0] = e;
    p[1] = e + 1;
    p[2] = e + 2;
    m += t;
    if (t == 3) [[unlikely]] {
      for (std::size_t b = c + 3; K[b] <= khi; ++b) {
        if (m == kCap) {
          n = m;
          test(A, B, period, out);
          m = 0;
        }
        at[m++] = (a << 32) | b;
      }
      if (m > kCap - kSlack) {  // keep the room of the anchor's other windows
        n = m;
        test(A, B, period, out);
        m = 0;
      }
    }
    n = m;
  }
  // Appends (a, b) for b in [b0, b0 + count): a query's column of a dense table. Two entries
  // are stored unconditionally: a finer object's column of a coarse table is nearly always
  // empty or single (storing eight, as before, cost more than the rare loop).
  void take_range(const CellGrid& A, const CellGrid& B, const double* period, WorkerPairs& out,
                  std::uint64_t a, std::uint32_t b0, std::uint32_t count) {
    unsigned m = n;
    const std::uint64_t e = (a << 32) | b0;
    at[m] = e;
    at[m + 1] = e + 1;
    m += std::min(count, 2u);
    if (count > 2) [[unlikely]] {
      for (std::uint32_t k = 2; k < count; ++k) {
        if (m == kCap) {
          n = m;
          test(A, B, period, out);
          m = 0;
        }
        at[m++] = e + k;
      }
      if (m > kCap - kSlack) {
        n = m;
        test(A, B, period, out);
        m = 0;
      }
    }
    n = m;
  }
  // Tests the gathered pairs (no cell shift: interior anchors) and empties the batch.
  void test(const CellGrid& A, const CellGrid& B, const double* period, WorkerPairs& out) {
    const unsigned m = n;
    out.reserve_more(m);
    out.candidates += m;
    const Slot* sa = A.slot.data();
    const Slot* sb = B.slot.data();
    const std::uint64_t* e = at;
    PairWriter w(out);
    if (Periodic && shifted) {
      const double p[3] = {period[0], period[1], period[2]};
      for (unsigned i = 0; i < m; ++i) {
        __builtin_prefetch(&sb[e[i + kAhead] & 0xffffffffu]);
        const Slot& x = sa[e[i] >> 32];
        const Slot& y = sb[e[i] & 0xffffffffu];
        const int sh[3] = {x.wrap[0] - y.wrap[0], x.wrap[1] - y.wrap[1], x.wrap[2] - y.wrap[2]};
        w.put(overlap_shifted_flat(x.box, y.box, sh, p), x.id, y.id, sh);
      }
    } else {
      for (unsigned i = 0; i < m; ++i) {
        __builtin_prefetch(&sb[e[i + kAhead] & 0xffffffffu]);
        const Slot& x = sa[e[i] >> 32];
        const Slot& y = sb[e[i] & 0xffffffffu];
        w.put_open(overlap_open_flat(x.box, y.box), x.id, y.id);
      }
    }
    w.commit(out);
    n = 0;
  }
};

}  // namespace mgcd::detail
