#include "mgcd/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <chrono>
#include <thread>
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

namespace mgcd {
namespace {

// for_pieces: every piece once per call, pieces beyond the thread count wrap around, a thread
// done with its own pieces takes the unstarted ones of a thread that is late, a nested call
// runs on the calling thread, and an exception reaches the caller after every piece has run.
TEST(ParallelPieces, EveryPieceOncePerCall) {
  for (int threads : {1, 2, 4}) {
    par::ThreadLimit limit(threads);
    const std::size_t pieces = 7;
    for (int call = 0; call < 200; ++call) {
      std::vector<std::atomic<int>> hits(pieces);
      par::for_pieces(pieces, [&](std::size_t k) {
        hits[k].fetch_add(1);
        volatile double s = 0;  // some work, so that the helpers are really needed
        for (int i = 0; i < 2000; ++i) s = s + std::sqrt(static_cast<double>(i + k));
      });
      for (std::size_t k = 0; k < pieces; ++k)
        ASSERT_EQ(hits[k].load(), 1) << "piece " << k << " call " << call;
    }
  }
}

// A helper held inside its first piece: the caller runs its own pieces and then the held
// helper's unstarted one (piece 3 releases piece 1, so only a taken piece 3 ends the call).
TEST(ParallelPieces, AThreadOutOfItsPiecesTakesThoseALateThreadHasNotStarted) {
  par::ThreadLimit limit(2);
  if (par::max_threads() < 2) GTEST_SKIP() << "one thread";
  for (int call = 0; call < 20; ++call) {
    std::atomic<bool> released{false};
    std::atomic<bool> timed_out{false};
    std::vector<std::thread::id> who(4);
    par::for_pieces(4, [&](std::size_t k) {
      who[k] = std::this_thread::get_id();
      if (k == 1) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (!released.load() && std::chrono::steady_clock::now() < until)
          std::this_thread::yield();
        if (!released.load()) timed_out.store(true);
      }
      if (k == 3) released.store(true);
    });
    ASSERT_FALSE(timed_out.load()) << "piece 3 was never run while piece 1 waited, call " << call;
    // Piece 1 was taken by whichever thread came first; piece 3 by the other one.
    EXPECT_NE(who[1], who[3]) << "call " << call;
  }
}

TEST(ParallelPieces, NestedCallsAndExceptions) {
  par::ThreadLimit limit(2);
  std::atomic<int> inner{0};
  par::for_pieces(2, [&](std::size_t) {
    const std::thread::id me = std::this_thread::get_id();
    par::for_pieces(3, [&](std::size_t) {
      EXPECT_EQ(std::this_thread::get_id(), me);
      inner.fetch_add(1);
    });
  });
  EXPECT_EQ(inner.load(), 6);
  std::atomic<int> ran{0};
  EXPECT_THROW(par::for_pieces(4,
                               [&](std::size_t k) {
                                 ran.fetch_add(1);
                                 if (k == 1) throw std::runtime_error("piece 1");
                               }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 4);
}

}  // namespace
}  // namespace mgcd

namespace mgcd {
namespace {

// The profiler: outermost calls only, by label, with their pieces, work and longest piece; a
// label's scope; nothing recorded when off.
TEST(ParallelProfile, RecordsOutermostCallsByLabel) {
  par::ThreadLimit limit(2);
  auto spin = [] {
    volatile double s = 0;
    for (int i = 0; i < 20000; ++i) s = s + std::sqrt(static_cast<double>(i));
  };
  par::parallel_for(0, 8, 1, [&](std::size_t, std::size_t) { spin(); });  // off: not recorded
  par::profile_start();
  {
    par::ProfileLabel label("outer");
    par::parallel_for(0, 8, 1, [&](std::size_t, std::size_t) {
      spin();
      par::parallel_for(0, 4, 1, [&](std::size_t, std::size_t) { spin(); });  // nested
    });
    par::for_pieces(3, [&](std::size_t) { spin(); });
    par::TaskGroup g;
    g.run(spin);
    g.run(spin);
    g.wait();
  }
  {
    par::ProfileLabel label("single");
    par::parallel_for(0, 1, 1, [&](std::size_t, std::size_t) { spin(); });
  }
  const par::ProfileReport r = par::profile_stop();
  par::parallel_for(0, 8, 1, [&](std::size_t, std::size_t) { spin(); });  // off again
  const par::RegionStats* outer = nullptr;
  const par::RegionStats* single = nullptr;
  for (const par::ProfileEntry& e : r.regions) {
    if (e.label == "outer") outer = &e.stats;
    if (e.label == "single") single = &e.stats;
  }
  ASSERT_NE(outer, nullptr);
  ASSERT_NE(single, nullptr);
  EXPECT_EQ(outer->calls, 3u);            // parallel_for, for_pieces, the task group
  EXPECT_EQ(outer->pieces, 8u + 3u + 2u);  // the nested calls are inside their pieces
  EXPECT_GT(outer->busy, 0.0);
  EXPECT_LE(outer->longest, outer->busy);
  EXPECT_GE(outer->scope, outer->wall * 0.99);
  EXPECT_EQ(single->calls, 1u);
  EXPECT_EQ(single->single_calls, 1u);
  EXPECT_GT(single->single, 0.0);
  EXPECT_GE(r.wall, outer->wall + single->wall);
}

}  // namespace
}  // namespace mgcd
