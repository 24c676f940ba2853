#include "mgcd/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <utility>
#include <vector>

namespace mgcd {
namespace {

TEST(Parallel, ForCoversEveryIndexOnce) {
  std::vector<std::atomic<int>> hits(10007);
  par::parallel_for(0, hits.size(), 97, [&](std::size_t b, std::size_t e) {
    EXPECT_LE(e - b, 97u);
    for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
  });
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(Parallel, ReduceIsBitwiseIdenticalForAnyThreadCount) {
  // A sum whose rounding depends on the order: the result must not depend on threads.
  std::vector<double> v(200003);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(static_cast<double>(i)) * 1e-3 + 1e5;
  auto sum = [&] {
    return par::reduce(
        std::size_t{0}, v.size(), 1000, 0.0,
        [&](std::size_t b, std::size_t e, double acc) {
          for (std::size_t i = b; i < e; ++i) acc += v[i];
          return acc;
        },
        [](double a, double b) { return a + b; });
  };
  double ref;
  {
    par::ThreadLimit one(1);
    ref = sum();
  }
  for (int t : {2, 4, 8}) {
    par::ThreadLimit limit(t);
    EXPECT_EQ(sum(), ref) << t << " threads";
  }
}

TEST(Parallel, ReduceInOrderRunsPiecesInOrderAndMatchesReduce) {
  std::vector<double> v(100001);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::cos(static_cast<double>(i)) * 1e-3 + 1e5;
  auto body = [&](std::size_t b, std::size_t e, double acc) {
    for (std::size_t i = b; i < e; ++i) acc += v[i];
    return acc;
  };
  auto join = [](double a, double b) { return a + b; };
  const double parallel = par::reduce(std::size_t{0}, v.size(), 777, 0.0, body, join);
  std::vector<std::pair<std::size_t, std::size_t>> seen;  // no lock: one thread by contract
  const double ordered = par::reduce_in_order(
      std::size_t{0}, v.size(), 777, 0.0,
      [&](std::size_t b, std::size_t e, double acc) {
        seen.emplace_back(b, e);
        return body(b, e, acc);
      },
      join);
  EXPECT_EQ(ordered, parallel);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front().first, 0u);
  EXPECT_EQ(seen.back().second, v.size());
  for (std::size_t k = 1; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].first, seen[k - 1].second) << "piece " << k << " out of order";
    EXPECT_LE(seen[k].second - seen[k].first, 777u);
  }
}

TEST(Parallel, ThreadLimitCapsParallelism) {
  par::ThreadLimit one(1);
  EXPECT_EQ(par::max_threads(), 1);
}

}  // namespace
}  // namespace mgcd
