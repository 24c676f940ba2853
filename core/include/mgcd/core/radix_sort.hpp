#pragma once
/// Stable LSD radix sort over 64-bit keys, parallel over fixed blocks (par::parallel_for), so
/// the result — the unique stable order — is the same for any thread count. Used to bin objects
/// into cells (counting sort of cell keys) and to put pair lists in (i, j) order.

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "mgcd/core/parallel.hpp"

namespace mgcd {

/// Reusable scratch of radix_sort (kept by the caller so that warm calls do not allocate).
struct RadixScratch {
  std::vector<std::uint32_t> histogram;
  [[nodiscard]] std::size_t bytes() const noexcept {
    return histogram.capacity() * sizeof(std::uint32_t);
  }
};

/// Number of bits needed to hold values 0 .. n-1 (at least 1).
[[nodiscard]] constexpr int bits_for(std::uint64_t n) noexcept {
  int b = 1;
  while (b < 64 && (std::uint64_t{1} << b) < n) ++b;
  return b;
}

/// Elements per block of radix_sort's passes (each block counts its own histogram).
inline constexpr std::size_t kRadixBlock = std::size_t{1} << 15;

/// The digit width radix_sort uses for n elements and key_bits: each pass reads and writes every
/// element and clears a histogram per block; the width (4..12 bits) that minimises
/// passes * (2n + buckets * blocks).
[[nodiscard]] inline int radix_digit_bits(std::size_t n, int key_bits) noexcept {
  const std::size_t blocks = (n + kRadixBlock - 1) / kRadixBlock;
  int bits = 12;
  double best = 0.0;
  for (int d = 4; d <= 12; ++d) {
    const int passes = (key_bits + d - 1) / d;
    const double cost =
        passes * (2.0 * static_cast<double>(n) +
                  static_cast<double>(std::size_t{1} << d) * static_cast<double>(blocks));
    if (d == 4 || cost < best) {
      best = cost;
      bits = d;
    }
  }
  return bits;
}

namespace detail {
// One pass's per-block histograms (blocks of kRadixBlock) of the digit (key >> shift) & (buckets
// - 1), at hist[b * buckets].
template <class T, class KeyFn>
void count_digit(const T* src, std::size_t n, std::uint32_t* hist, std::size_t buckets, int shift,
                 KeyFn key) {
  const std::size_t blocks = (n + kRadixBlock - 1) / kRadixBlock;
  par::parallel_for(0, blocks, 1, [=](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      std::uint32_t* h = hist + b * buckets;
      std::fill(h, h + buckets, 0u);
      const std::size_t e = std::min(n, (b + 1) * kRadixBlock);
      for (std::size_t x = b * kRadixBlock; x < e; ++x) ++h[(key(src[x]) >> shift) & (buckets - 1)];
    }
  });
}

// The histograms turned into offsets, digit-major then block (stable); digit_start (if not null,
// buckets + 1 entries) gets each digit's first index. Returns whether one digit holds all n.
inline bool digit_offsets(std::uint32_t* hist, std::size_t n, std::size_t buckets,
                          std::uint32_t* digit_start) {
  const std::size_t blocks = (n + kRadixBlock - 1) / kRadixBlock;
  std::uint32_t run = 0;
  bool trivial = false;
  for (std::size_t d = 0; d < buckets; ++d) {
    if (digit_start != nullptr) digit_start[d] = run;
    const std::uint32_t first = run;
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::uint32_t c = hist[b * buckets + d];
      hist[b * buckets + d] = run;
      run += c;
    }
    if (run - first == n) trivial = true;
  }
  if (digit_start != nullptr) digit_start[buckets] = run;
  return trivial;
}

// The stable scatter of one pass by the offsets of digit_offsets. Locals only in the loop: a T
// with char members (cell items, pairs) may alias anything when stored, and captured references
// would be reloaded after every element.
template <class T, class KeyFn>
void scatter_digit(const T* src, T* dst, std::size_t n, std::uint32_t* hist, std::size_t buckets,
                   int shift, KeyFn key) {
  const std::size_t blocks = (n + kRadixBlock - 1) / kRadixBlock;
  par::parallel_for(0, blocks, 1, [=](std::size_t b0, std::size_t b1) {
    const std::uint64_t mask = buckets - 1;
    for (std::size_t b = b0; b < b1; ++b) {
      std::uint32_t* h = hist + b * buckets;
      const std::size_t e = std::min(n, (b + 1) * kRadixBlock);
      for (std::size_t x = b * kRadixBlock; x < e; ++x) {
        const T v = src[x];
        dst[h[(key(v) >> shift) & mask]++] = v;
      }
    }
  });
}

template <class T, class A1, class A2, class KeyFn>
void radix_sort_passes(std::vector<T, A1>& data, std::vector<T, A2>& tmp, int key_bits, KeyFn key,
                       RadixScratch& scratch, bool first_counted) {
  const std::size_t n = data.size();
  if (n < 2 || key_bits <= 0) return;
  if (n <= 64) {  // insertion sort: stable, no buffers
    for (std::size_t a = 1; a < n; ++a) {
      T v = data[a];
      const std::uint64_t kv = key(v);
      std::size_t b = a;
      while (b > 0 && key(data[b - 1]) > kv) {
        data[b] = data[b - 1];
        --b;
      }
      data[b] = v;
    }
    return;
  }
  const std::size_t blocks = (n + kRadixBlock - 1) / kRadixBlock;
  const int kDigitBits = radix_digit_bits(n, key_bits);
  const std::size_t kBuckets = std::size_t{1} << kDigitBits;
  tmp.resize(n);
  scratch.histogram.resize(blocks * kBuckets);
  std::uint32_t* hist = scratch.histogram.data();
  T* src = data.data();
  T* dst = tmp.data();
  bool in_tmp = false;
  for (int shift = 0; shift < key_bits; shift += kDigitBits) {
    if (!(first_counted && shift == 0)) count_digit(src, n, hist, kBuckets, shift, key);
    // A digit holding every element skips the pass.
    if (digit_offsets(hist, n, kBuckets, nullptr)) continue;
    scatter_digit(src, dst, n, hist, kBuckets, shift, key);
    std::swap(src, dst);
    in_tmp = !in_tmp;
  }
  if (in_tmp) {
    if constexpr (std::is_same_v<A1, A2>)
      data.swap(tmp);
    else
      std::copy(tmp.begin(), tmp.end(), data.begin());
  }
}
}  // namespace detail

/// Sorts `data` stably by key(x), every key below 2^key_bits. `tmp` is used as the second buffer
/// (its contents are lost; it is resized to data.size()). With the same allocator type the two
/// vectors may swap buffers; with different ones the result is copied back into data's.
template <class T, class A1, class A2, class KeyFn>
void radix_sort(std::vector<T, A1>& data, std::vector<T, A2>& tmp, int key_bits, KeyFn key,
                RadixScratch& scratch) {
  detail::radix_sort_passes(data, tmp, key_bits, key, scratch, false);
}

/// radix_sort, the first pass's histograms counted by the caller (in a pass it makes anyway,
/// saving a read of every element): for data.size() > 64, scratch.histogram holds for each block
/// b of kRadixBlock elements the 2^d counts of key & (2^d - 1), d = radix_digit_bits(n,
/// key_bits), at [b * 2^d, (b + 1) * 2^d). For 64 elements or fewer the counts are not read.
template <class T, class A1, class A2, class KeyFn>
void radix_sort_counted(std::vector<T, A1>& data, std::vector<T, A2>& tmp, int key_bits, KeyFn key,
                        RadixScratch& scratch) {
  detail::radix_sort_passes(data, tmp, key_bits, key, scratch, true);
}

/// The same stable order as radix_sort, for large arrays beyond the caches: one counting pass on
/// the top digit (up to 12 bits) over fixed blocks, then each top-digit bucket sorted on the
/// remaining bits by an LSD sort of its own, which runs in cache (buckets of ~2^10 elements or
/// more). Two passes over memory instead of one per digit (the pair merge at 1e7 boxes: four).
/// Falls back to radix_sort below 2^21 elements or for short keys. `tmp` is resized to
/// data.size(); the result is in data.
template <class T, class A1, class A2, class KeyFn>
void radix_sort_top_first(std::vector<T, A1>& data, std::vector<T, A2>& tmp, int key_bits,
                          KeyFn key, RadixScratch& scratch) {
  constexpr int kLocalMaxBits = 10;  // the local histogram below has 2^10 entries
  const std::size_t n = data.size();
  // Buckets of about 2^10 elements or more (a local pass clears and scans a histogram of up to
  // 2^10 entries), at most 2^12 of them; below 2^21 elements (and for short keys) the arrays fit
  // the caches well enough for radix_sort's passes.
  const int top_bits = std::min(12, bits_for(n) - 10);
  if (n < (std::size_t{1} << 21) || key_bits <= top_bits + kLocalMaxBits) {
    radix_sort(data, tmp, key_bits, key, scratch);
    return;
  }
  const std::size_t top_buckets = std::size_t{1} << top_bits;
  const std::size_t blocks = (n + kRadixBlock - 1) / kRadixBlock;
  const int low_bits = key_bits - top_bits;
  tmp.resize(n);
  scratch.histogram.resize(blocks * top_buckets + top_buckets + 1);
  std::uint32_t* hist = scratch.histogram.data();
  std::uint32_t* bucket_start = hist + blocks * top_buckets;  // top_buckets + 1 entries
  detail::count_digit(data.data(), n, hist, top_buckets, low_bits, key);
  detail::digit_offsets(hist, n, top_buckets, bucket_start);
  detail::scatter_digit(data.data(), tmp.data(), n, hist, top_buckets, low_bits, key);
  // Each bucket: LSD passes of equal width (<= kLocalMaxBits) between tmp and data, in cache.
  const int passes = (low_bits + kLocalMaxBits - 1) / kLocalMaxBits;
  const int width = (low_bits + passes - 1) / passes;
  par::parallel_for(0, top_buckets, 16, [&](std::size_t d0, std::size_t d1) {
    const KeyFn k = key;
    std::uint32_t count[1024];  // 2^kLocalMaxBits
    const std::size_t buckets = std::size_t{1} << width;
    const std::uint64_t mask = buckets - 1;
    for (std::size_t d = d0; d < d1; ++d) {
      const std::size_t lo = bucket_start[d], hi = bucket_start[d + 1];
      if (hi - lo < 2) {
        if (hi > lo) data[lo] = tmp[lo];
        continue;
      }
      T* from = tmp.data() + lo;
      T* to = data.data() + lo;
      const std::size_t m = hi - lo;
      for (int p = 0; p < passes; ++p) {
        const int sh = p * width;
        std::fill(count, count + buckets, 0u);
        for (std::size_t x = 0; x < m; ++x) ++count[(k(from[x]) >> sh) & mask];
        std::uint32_t at = 0;
        for (std::size_t q = 0; q < buckets; ++q) {
          const std::uint32_t c = count[q];
          count[q] = at;
          at += c;
        }
        for (std::size_t x = 0; x < m; ++x) {
          const T v = from[x];
          to[count[(k(v) >> sh) & mask]++] = v;
        }
        std::swap(from, to);
      }
      if (from != data.data() + lo) std::copy(from, from + m, data.data() + lo);
    }
  });
}

}  // namespace mgcd
