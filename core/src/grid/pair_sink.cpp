#include "grid/pair_sink.hpp"

#include <algorithm>

#include "mgcd/core/assert.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {

constexpr std::size_t kRunBlock = 32768;
constexpr std::size_t kShortRun = 16;
constexpr std::size_t kFilterBlock = 8192;  // pairs per block of a filtered merge

// Sorts a run of pairs of one i by j: insertion for the short runs of most objects, std::sort
// for the long ones (a big box among many small). (i, j) is unique in a pair list, so the order
// is the one a stable sort by (i, j) gives.
void sort_run_by_j(Pair* p, std::size_t n) {
  if (n > kShortRun) {
    std::sort(p, p + n, [](const Pair& a, const Pair& b) { return a.j < b.j; });
    return;
  }
  for (std::size_t a = 1; a < n; ++a) {
    const Pair v = p[a];
    std::size_t b = a;
    while (b > 0 && p[b - 1].j > v.j) {
      p[b] = p[b - 1];
      --b;
    }
    p[b] = v;
  }
}

// Pairs sorted by i, each run of one i sorted by j: the (i, j) order, over fixed blocks of
// kRunBlock pairs (the same result for any thread count). A block owns the runs that begin in it,
// whole (a run may reach into the next blocks). The owned ranges are found first, reading only,
// so the sorts never touch a pair another block reads or writes. bounds: scratch, 2 per block.
void sort_runs_by_j(PairList& pairs, std::vector<std::size_t>& bounds) {
  Pair* p = pairs.data();
  const std::size_t n = pairs.size();
  const std::size_t blocks = (n + kRunBlock - 1) / kRunBlock;
  bounds.resize(2 * blocks);
  std::size_t* first = bounds.data();  // the block's first run start (its end if none)
  std::size_t* last = first + blocks;  // the end of its last run: the next block's first start
  par::parallel_for(0, blocks, 1, [p, n, first](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      std::size_t s = b * kRunBlock;
      const std::size_t e = std::min(n, s + kRunBlock);
      while (s > 0 && s < e && p[s].i == p[s - 1].i) ++s;  // the run of a block before
      first[b] = s;
    }
  });
  std::size_t next = n;
  for (std::size_t b = blocks; b-- > 0;) {
    last[b] = next;
    if (first[b] < std::min(n, (b + 1) * kRunBlock)) next = first[b];
  }
  par::parallel_for(0, blocks, 1, [p, n, first, last](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      if (first[b] >= std::min(n, (b + 1) * kRunBlock)) continue;  // inside a longer run
      for (std::size_t s = first[b]; s < last[b];) {
        std::size_t t = s + 1;
        while (t < last[b] && p[t].i == p[s].i) ++t;
        if (t - s > 1) sort_run_by_j(p + s, t - s);
        s = t;
      }
    }
  });
}

}  // namespace

MergeCounts PairSink::merge(PairList& out, std::size_t n_boxes, const PairFilter* filter) {
  MergeCounts counts;
  workers_.for_each([&](const WorkerPairs& w) {
    counts.found += w.count;
    counts.candidates += w.candidates;
  });
  // `out` comes cleared, so a resize past its capacity would allocate exactly the new count: a
  // list that grows by a few pairs per build (a bed settling) then got a fresh buffer at every
  // build, each page faulted in again and the old one left as a hole in the heap. An eighth of
  // headroom makes that rare.
  auto size_out = [&out](std::size_t total) {
    if (total > out.capacity()) out.reserve(total + total / 8);
    out.resize(total);
  };
  if (filter == nullptr) {
    size_out(counts.found);
    std::size_t at = 0;
    workers_.for_each([&](const WorkerPairs& w) {
      std::copy(w.buf.begin(), w.buf.begin() + static_cast<std::ptrdiff_t>(w.count),
                out.begin() + static_cast<std::ptrdiff_t>(at));
      at += w.count;
    });
  } else {
    blocks_.clear();
    workers_.for_each([&](WorkerPairs& w) {
      for (std::size_t s = 0; s < w.count; s += kFilterBlock)
        blocks_.push_back(Block{w.buf.data() + s, std::min(kFilterBlock, w.count - s), 0, 0});
    });
    par::parallel_for(0, blocks_.size(), 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b)
        blocks_[b].kept = filter->keep(std::span<Pair>(blocks_[b].begin, blocks_[b].size));
    });
    std::size_t total = 0;
    for (Block& b : blocks_) {
      b.at = total;
      total += b.kept;
    }
    size_out(total);
    par::parallel_for(0, blocks_.size(), 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b)
        std::copy(blocks_[b].begin, blocks_[b].begin + blocks_[b].kept,
                  out.begin() + static_cast<std::ptrdiff_t>(blocks_[b].at));
    });
  }
  // By i (a radix sort of half the key bits), then each run of one i by j: an object has few
  // partners, so the runs are short (at 1e6 monosize boxes, 0.4 pairs per object).
  radix_sort_top_first(
      out, tmp_, bits_for(n_boxes), [](const Pair& p) { return std::uint64_t{p.i}; }, radix_);
  sort_runs_by_j(out, run_bounds_);
  if constexpr (asserts_enabled()) {
    for (std::size_t q = 0; q < out.size(); ++q) {
      MGCD_ASSERT(out[q].i < out[q].j && out[q].j < n_boxes, "a merged pair needs i < j < n");
      MGCD_ASSERT(q == 0 || pair_key(out[q - 1]) < pair_key(out[q]),
                  "merged pairs sorted by (i, j), each once");
    }
  }
  return counts;
}

std::size_t PairSink::bytes() const {
  std::size_t s =
      capacity_bytes(tmp_) + radix_.bytes() + run_bounds_.capacity() * sizeof(std::size_t);
  workers_.for_each([&](const WorkerPairs& w) { s += capacity_bytes(w.buf); });
  return s;
}

}  // namespace mgcd::detail
