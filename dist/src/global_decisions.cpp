#include "mgcd/dist/global_decisions.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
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

double global_kth_smallest(const Comm& comm, std::span<const double> mine, std::uint64_t k) {
  double v_max = 0.0;
  for (double v : mine) v_max = std::max(v_max, v);
  v_max = comm.max(v_max);
  if (!(v_max > 0.0)) return 0.0;
  constexpr std::size_t kBuckets = 1024;
  const double scale = static_cast<double>(kBuckets) / v_max;
  const auto bucket = [&](double v) {
    return std::min(kBuckets - 1, static_cast<std::size_t>(v * scale));
  };
  std::vector<std::uint64_t> counts(kBuckets, 0);
  for (double v : mine) ++counts[bucket(v)];
  comm.sum(counts);
  std::uint64_t below = 0;
  std::size_t hit = 0;
  while (hit < kBuckets && below + counts[hit] <= k) below += counts[hit++];
  if (hit == kBuckets) throw std::out_of_range("global_kth_smallest: k beyond the values");
  std::vector<double> in_bucket;
  for (double v : mine)
    if (bucket(v) == hit) in_bucket.push_back(v);
  std::vector<double> all = comm.allgather_values(std::span<const double>(in_bucket));
  const auto r = static_cast<std::ptrdiff_t>(k - below);
  std::nth_element(all.begin(), all.begin() + r, all.end());
  return all[static_cast<std::size_t>(r)];
}

std::vector<double> global_kth_bounds(const Comm& comm, std::span<const double> mine,
                                      double max, std::span<const std::uint64_t> ks) {
  std::vector<double> out(ks.size(), 0.0);
  if (!(max > 0.0)) return out;
  constexpr std::size_t kBuckets = 1024;
  const double scale = static_cast<double>(kBuckets) / max;
  std::vector<std::uint64_t> counts(kBuckets, 0);
  for (double v : mine) ++counts[std::min(kBuckets - 1, static_cast<std::size_t>(v * scale))];
  comm.sum(counts);
  for (std::size_t q = 0; q < ks.size(); ++q) {
    std::uint64_t below = 0;
    std::size_t hit = 0;
    while (hit < kBuckets && below + counts[hit] <= ks[q]) below += counts[hit++];
    if (hit == kBuckets) throw std::out_of_range("global_kth_bounds: k beyond the values");
    // (The top bucket's edge is max itself; a lower edge gets a relative 1e-12 on top, for the
    // roundings of v * scale that filed a value just above it in the bucket below.)
    out[q] = hit + 1 == kBuckets ? max : static_cast<double>(hit + 1) / scale * (1.0 + 1e-12);
  }
  return out;
}

}  // namespace mgcd::dist
