#pragma once
/// The project's one parallel layer (STYLE habit 5). Nothing else includes oneTBB: every
/// parallel loop, reduction, task group and per-worker buffer of core, dem, io and the apps goes
/// through here, so a serial reference build is one CMake switch (-DMGCD_PARALLEL=serial).
///
/// Determinism: parallel_for with a grain splits [begin, end) the same way for any thread count
/// (simple partitioning: halving until a piece is at most `grain` long), and reduce() joins the
/// pieces in a fixed tree, so a floating-point sum does not depend on the number of threads.
///
/// Backends (CMake MGCD_PARALLEL): tbb (production), serial (reference runs), threads (plain
/// std::thread, for ThreadSanitizer, which cannot see inside Debian's uninstrumented libtbb).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mgcd/core/detail/region_profile.hpp"
#include "mgcd/core/detail/split_tree.hpp"
#include "mgcd/core/detail/team.hpp"

#if MGCD_PARALLEL_TBB
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>
#elif MGCD_PARALLEL_THREADS
#include "mgcd/core/detail/parallel_threads.hpp"
#endif

namespace mgcd::par {

/// Caps the number of threads every parallel call in this process may use while it lives
/// (oneTBB global_control). n <= 0 means "all hardware threads".
class ThreadLimit {
 public:
  explicit ThreadLimit(int n);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
#if MGCD_PARALLEL_TBB
  oneapi::tbb::global_control control_;
#elif MGCD_PARALLEL_THREADS
  int previous_;
#endif
};

/// Threads the next parallel call may use (1 in the serial build).
[[nodiscard]] int max_threads() noexcept;
/// Hardware threads of this machine.
[[nodiscard]] int hardware_threads() noexcept;
/// True in the serial build (-DMGCD_PARALLEL=serial).
[[nodiscard]] bool serial_backend() noexcept;

namespace detail {

template <class F>
void for_impl(std::size_t begin, std::size_t end, std::size_t grain, F&& f) {
#if MGCD_PARALLEL_TBB
  oneapi::tbb::parallel_for(
      oneapi::tbb::blocked_range<std::size_t>(begin, end, grain),
      [&](const oneapi::tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); },
      oneapi::tbb::simple_partitioner{});
#elif MGCD_PARALLEL_THREADS
  std::vector<std::pair<std::size_t, std::size_t>> pieces;
  split_pieces(begin, end, grain, pieces);
  run_indexed(pieces.size(), [&](std::size_t k) { f(pieces[k].first, pieces[k].second); });
#else
  // Same pieces as the simple partitioner would make, run in order.
  for_each_piece(begin, end, grain, f);
#endif
}

template <class T, class Body, class Join>
T reduce_impl(std::size_t begin, std::size_t end, std::size_t grain, T identity, Body&& body,
              Join&& join) {
#if MGCD_PARALLEL_TBB
  return oneapi::tbb::parallel_deterministic_reduce(
      oneapi::tbb::blocked_range<std::size_t>(begin, end, grain), identity,
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, T acc) {
        return body(r.begin(), r.end(), std::move(acc));
      },
      join, oneapi::tbb::simple_partitioner{});
#elif MGCD_PARALLEL_THREADS
  std::vector<std::pair<std::size_t, std::size_t>> pieces;
  split_pieces(begin, end, grain, pieces);
  std::vector<std::optional<T>> leaves(pieces.size());
  run_indexed(pieces.size(), [&](std::size_t k) {
    leaves[k].emplace(body(pieces[k].first, pieces[k].second, T(identity)));
  });
  // Join in the tree the splitting made: leaves come out of it left to right.
  std::size_t next = 0;
  auto leaf = [&](std::size_t, std::size_t) { return std::move(*leaves[next++]); };
  return reduce_tree<T>(begin, end, grain, leaf, join);
#else
  auto leaf = [&](std::size_t lo, std::size_t hi) { return body(lo, hi, T(identity)); };
  return reduce_tree<T>(begin, end, grain, leaf, join);
#endif
}

}  // namespace detail

/// Calls f(b, e) on pieces [b, e) that cover [begin, end). Pieces are at most `grain` long and
/// their boundaries depend only on (begin, end, grain), never on the thread count.
template <class F>
void parallel_for(std::size_t begin, std::size_t end, std::size_t grain, F&& f) {
  if (end <= begin) return;
  if (grain == 0) grain = 1;
  if (detail::profiling()) [[unlikely]] {
    detail::Region region;
    auto timed = [&](std::size_t b, std::size_t e) { region.piece(f, b, e); };
    detail::for_impl(begin, end, grain, timed);
    return;
  }
  detail::for_impl(begin, end, grain, f);
}

/// Calls f(k) for every k in [0, count), at the same time where threads allow, piece k on
/// thread k mod T of a team of T = max_threads() threads (the caller is thread 0; a static
/// assignment, for owner-computes stages: a piece's data stays in one core's cache across stages
/// and steps), except that a thread out of its own pieces takes those a late thread has not
/// started (detail/team.hpp). For work whose result does not depend on which thread runs which
/// piece.
template <class F>
void for_pieces(std::size_t count, F&& f) {
  if (count == 0) return;
  auto run = [&](std::size_t k) { f(k); };
  auto dispatch = [&](auto& body) {
#if MGCD_PARALLEL_TBB || MGCD_PARALLEL_THREADS
    using Body = std::remove_reference_t<decltype(body)>;
    detail::team_run(
        count, static_cast<std::size_t>(max_threads()),
        [](void* ctx, std::size_t k) { (*static_cast<Body*>(ctx))(k); }, &body);
#else
    for (std::size_t k = 0; k < count; ++k) body(k);
#endif
  };
  if (detail::profiling()) [[unlikely]] {
    detail::Region region;
    auto piece = [&](std::size_t b, std::size_t) { run(b); };
    auto timed = [&](std::size_t k) { region.piece(piece, k, k + 1); };
    dispatch(timed);
    return;
  }
  dispatch(run);
}

/// Deterministic reduction: body(b, e, acc) -> acc over pieces as in parallel_for, joined by
/// join(left, right) in a fixed tree. The result is bitwise the same for any thread count.
template <class T, class Body, class Join>
[[nodiscard]] T reduce(std::size_t begin, std::size_t end, std::size_t grain, T identity,
                       Body&& body, Join&& join) {
  if (end <= begin) return identity;
  if (grain == 0) grain = 1;
  if (detail::profiling()) [[unlikely]] {
    detail::Region region;
    auto timed = [&](std::size_t b, std::size_t e, T acc) {
      return region.piece_value<T>(body, b, e, std::move(acc));
    };
    return detail::reduce_impl<T>(begin, end, grain, std::move(identity), timed, join);
  }
  return detail::reduce_impl<T>(begin, end, grain, std::move(identity), body, join);
}

/// reduce() run on the calling thread, its pieces in order (left to right): the same pieces and
/// join tree, so the same result bitwise, for a body whose pieces may not run at the same time
/// (one that scatters into shared arrays and relies on the order of its pieces).
template <class T, class Body, class Join>
[[nodiscard]] T reduce_in_order(std::size_t begin, std::size_t end, std::size_t grain, T identity,
                                Body&& body, Join&& join) {
  if (end <= begin) return identity;
  if (grain == 0) grain = 1;
  auto leaf = [&](std::size_t lo, std::size_t hi) { return body(lo, hi, T(identity)); };
  return detail::reduce_tree<T>(begin, end, grain, leaf, join);
}

/// The boundaries of the pieces parallel_for() and reduce() make of [begin, end) with `grain`,
/// left to right: begin, ..., end (one entry when the range is empty).
inline void piece_bounds(std::size_t begin, std::size_t end, std::size_t grain,
                         std::vector<std::size_t>& out) {
  out.assign(1, begin);
  if (end <= begin) return;
  if (grain == 0) grain = 1;
  auto push = [&](std::size_t, std::size_t e) { out.push_back(e); };
  detail::for_each_piece(begin, end, grain, push);
}

/// Joins values made per piece of reduce(begin, end, grain, ...) (leaves[k]: piece k, left to
/// right) in reduce()'s tree: the same result bitwise as if reduce() had made them.
template <class T, class Join>
[[nodiscard]] T join_pieces(std::size_t begin, std::size_t end, std::size_t grain,
                            std::vector<T>& leaves, T identity, Join&& join) {
  if (end <= begin) return identity;
  if (grain == 0) grain = 1;
  std::size_t next = 0;
  auto leaf = [&](std::size_t, std::size_t) { return std::move(leaves[next++]); };
  return detail::reduce_tree<T>(begin, end, grain, leaf, join);
}

/// What the parallel calls did while profiling (profile_start .. profile_stop), per label.
struct RegionStats {
  std::uint64_t calls = 0;         ///< Outermost parallel calls.
  std::uint64_t pieces = 0;        ///< Pieces they ran.
  std::uint64_t single_calls = 0;  ///< Calls that ran one piece.
  double wall = 0.0;               ///< Seconds their calling threads spent in them.
  double busy = 0.0;               ///< Thread-seconds inside their pieces.
  /// Sum over the calls of each call's longest piece: the calls' critical path (a call's
  /// pieces are independent), what no number of threads can beat.
  double longest = 0.0;
  double single = 0.0;  ///< Wall seconds of the calls that ran one piece (serial work).
  /// Wall seconds the label was the calling thread's innermost one (its scope, less the scopes
  /// of labels inside it): scope - wall is its serial time outside parallel calls.
  double scope = 0.0;
};
struct ProfileEntry {
  std::string label;
  RegionStats stats;
};
struct ProfileReport {
  std::vector<ProfileEntry> regions;  ///< In the order their labels were first used.
  double wall = 0.0;                  ///< Seconds from profile_start to profile_stop.
};
/// Starts recording every outermost parallel call of this process (clears earlier records).
void profile_start();
/// Stops recording and returns what was recorded.
[[nodiscard]] ProfileReport profile_stop();

/// Labels the parallel calls this thread starts while it lives ("other" without one).
class ProfileLabel {
 public:
  explicit ProfileLabel(const char* label) noexcept;
  ~ProfileLabel();
  ProfileLabel(const ProfileLabel&) = delete;
  ProfileLabel& operator=(const ProfileLabel&) = delete;

 private:
  const char* previous_;
};

/// Time between every such thread's labels (profiling only): the innermost label of the calling
/// thread is charged its scope (RegionStats::scope).
namespace detail {
void charge_scope(const char* label) noexcept;
}

/// Runs the callables, possibly at the same time, and returns when all are done.
template <class... F>
void invoke(F&&... fs) {
#if MGCD_PARALLEL_TBB
  oneapi::tbb::parallel_invoke(std::forward<F>(fs)...);
#elif MGCD_PARALLEL_THREADS
  detail::ThreadGroup g;
  (g.run(std::forward<F>(fs)), ...);
  g.wait();
#else
  (fs(), ...);
#endif
}

/// A group of tasks run concurrently; wait() returns when all are done (and rethrows the first
/// exception one of them threw).
class TaskGroup {
 public:
  template <class F>
  void run(F&& f) {
    if (detail::profiling()) [[unlikely]] {  // the tasks up to wait() are one profiled call
      if (!region_) region_.emplace();
      run_plain([this, fn = std::forward<F>(f)]() {
        auto body = [&](std::size_t, std::size_t) { fn(); };
        region_->piece(body, 0, 1);
      });
      return;
    }
    run_plain(std::forward<F>(f));
  }
  void wait() {
#if MGCD_PARALLEL_TBB || MGCD_PARALLEL_THREADS
    group_.wait();
#endif
    region_.reset();
  }

 private:
  template <class F>
  void run_plain(F&& f) {
#if MGCD_PARALLEL_TBB || MGCD_PARALLEL_THREADS
    group_.run(std::forward<F>(f));
#else
    f();
#endif
  }

  std::optional<detail::Region> region_;
#if MGCD_PARALLEL_TBB
  oneapi::tbb::task_group group_;
#elif MGCD_PARALLEL_THREADS
  detail::ThreadGroup group_;
#endif
};

/// One T per worker thread, created on first use by that thread and kept across calls (so the
/// buffers inside are reused). local() must not be held across a parallel call. Iteration order
/// in for_each is unspecified: callers that need a fixed order sort what they collected.
template <class T>
class WorkerLocal {
 public:
  T& local() {
#if MGCD_PARALLEL_TBB || MGCD_PARALLEL_THREADS
    return ets_.local();
#else
    return one_;
#endif
  }
  template <class F>
  void for_each(F&& f) {
#if MGCD_PARALLEL_TBB
    for (T& t : ets_) f(t);
#elif MGCD_PARALLEL_THREADS
    ets_.for_each(f);
#else
    f(one_);
#endif
  }
  template <class F>
  void for_each(F&& f) const {
#if MGCD_PARALLEL_TBB
    for (const T& t : ets_) f(t);
#elif MGCD_PARALLEL_THREADS
    ets_.for_each(f);
#else
    f(one_);
#endif
  }

 private:
#if MGCD_PARALLEL_TBB
  oneapi::tbb::enumerable_thread_specific<T> ets_;
#elif MGCD_PARALLEL_THREADS
  detail::ThreadMap<T> ets_;
#else
  T one_;
#endif
};

/// Exclusive prefix sum in place over counts; returns the total. Serial: it is memory-bound and
/// only ever runs over per-block or per-cell counts here.
template <class T, class A>
T exclusive_scan(std::vector<T, A>& v) {
  T run{};
  for (auto& x : v) {
    const T c = x;
    x = run;
    run += c;
  }
  return run;
}

}  // namespace mgcd::par
