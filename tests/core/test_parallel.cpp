#include "mgcd/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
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

TEST(Parallel, ThreadLimitCapsParallelism) {
  par::ThreadLimit one(1);
  EXPECT_EQ(par::max_threads(), 1);
}

}  // namespace
}  // namespace mgcd
