#include "mgcd/dist/global_decisions.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace mgcd::dist {

TopTwo global_top_two(const Comm& comm, TopTwo mine) {
  const std::array<double, 2> v{mine.first, mine.second};
  const Bytes all = comm.allgather_same(std::as_bytes(std::span<const double>(v)));
  TopTwo out;
  for (std::size_t k = 0; k < all.size() / sizeof(double); ++k) {
    double d;
    std::memcpy(&d, all.data() + k * sizeof(double), sizeof d);
    out.add(d);
  }
  return out;
}

std::uint64_t quantile_rank(double quantile, std::uint64_t n) noexcept {
  return n == 0 ? 0 : static_cast<std::uint64_t>(quantile * static_cast<double>(n - 1));
}

namespace {

// Every rank's values counted in 1024 buckets of [0, max] (max > 0, the global maximum), the
// counts summed over the ranks: one collective.
struct GlobalBuckets {
  static constexpr std::size_t kBuckets = 1024;
  double scale = 0.0;
  std::vector<std::uint64_t> counts;

  GlobalBuckets(const Comm& comm, std::span<const double> mine, double max)
      : scale(static_cast<double>(kBuckets) / max), counts(kBuckets, 0) {
    for (double v : mine) ++counts[bucket(v)];
    comm.sum(counts);
  }
  [[nodiscard]] std::size_t bucket(double v) const {
    return std::min(kBuckets - 1, static_cast<std::size_t>(v * scale));
  }
  // The bucket that holds the k-th smallest value, and how many values lie below it.
  struct Hit {
    std::size_t bucket = 0;
    std::uint64_t below = 0;
  };
  [[nodiscard]] Hit find(std::uint64_t k, const char* who) const {
    Hit h;
    while (h.bucket < kBuckets && h.below + counts[h.bucket] <= k) h.below += counts[h.bucket++];
    if (h.bucket == kBuckets) throw std::out_of_range(std::string(who) + ": k beyond the values");
    return h;
  }
};

}  // namespace

double global_kth_smallest(const Comm& comm, std::span<const double> mine, std::uint64_t k) {
  double v_max = 0.0;
  for (double v : mine) v_max = std::max(v_max, v);
  v_max = comm.max(v_max);
  if (!(v_max > 0.0)) return 0.0;
  const GlobalBuckets buckets(comm, mine, v_max);
  const GlobalBuckets::Hit hit = buckets.find(k, "global_kth_smallest");
  std::vector<double> in_bucket;
  for (double v : mine)
    if (buckets.bucket(v) == hit.bucket) in_bucket.push_back(v);
  std::vector<double> all = comm.allgather_values(std::span<const double>(in_bucket));
  const auto r = static_cast<std::ptrdiff_t>(k - hit.below);
  std::nth_element(all.begin(), all.begin() + r, all.end());
  return all[static_cast<std::size_t>(r)];
}

std::vector<double> global_kth_bounds(const Comm& comm, std::span<const double> mine,
                                      double max, std::span<const std::uint64_t> ks) {
  std::vector<double> out(ks.size(), 0.0);
  if (!(max > 0.0)) return out;
  const GlobalBuckets buckets(comm, mine, max);
  for (std::size_t q = 0; q < ks.size(); ++q) {
    const std::size_t hit = buckets.find(ks[q], "global_kth_bounds").bucket;
    // (The top bucket's edge is max itself; a lower edge gets a relative 1e-12 on top, for the
    // roundings of v * scale that filed a value just above it in the bucket below.)
    out[q] = hit + 1 == GlobalBuckets::kBuckets
                 ? max
                 : static_cast<double>(hit + 1) / buckets.scale * (1.0 + 1e-12);
  }
  return out;
}

}  // namespace mgcd::dist
