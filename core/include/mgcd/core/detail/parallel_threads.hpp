#pragma once
/// The std::thread backend of parallel.hpp (-DMGCD_PARALLEL=threads). It exists for the
/// ThreadSanitizer build: Debian's libtbb is not instrumented, so TSan cannot see its
/// synchronisation and reports false races inside oneTBB (google/sanitizers#1004,
/// uxlfoundation/oneTBB#358). This backend runs the very same pieces on plain threads whose
/// synchronisation TSan does see, so a race in mgcd's own code is still caught.
/// Slow (threads are started per call): for checking, not for production.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "mgcd/core/detail/split_tree.hpp"

namespace mgcd::par::detail {

/// Current thread cap (0: hardware threads).
std::atomic<int>& thread_cap();
int effective_threads();

/// The pieces a simple partitioner makes of [begin, end).
inline void split_pieces(std::size_t b, std::size_t e, std::size_t grain,
                         std::vector<std::pair<std::size_t, std::size_t>>& out) {
  auto push = [&](std::size_t lo, std::size_t hi) { out.emplace_back(lo, hi); };
  for_each_piece(b, e, grain, push);
}

/// Runs task(k) for k in [0, count) on up to effective_threads() threads.
template <class Task>
void run_indexed(std::size_t count, Task&& task) {
  const std::size_t threads =
      std::min<std::size_t>(count, static_cast<std::size_t>(effective_threads()));
  if (threads <= 1) {
    for (std::size_t k = 0; k < count; ++k) task(k);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= count) return;
      try {
        task(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// A serial number for the calling thread, never reused within the process (unlike
/// std::thread::id, whose values come back once a thread has ended).
inline std::uint64_t thread_serial() {
  static std::atomic<std::uint64_t> counter{0};
  thread_local const std::uint64_t serial = counter.fetch_add(1) + 1;
  return serial;
}

template <class T>
class ThreadMap {
 public:
  T& local() {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = map_[thread_serial()];
    if (!slot) slot = std::make_unique<T>();
    return *slot;
  }
  template <class F>
  void for_each(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, t] : map_) f(*t);
  }
  template <class F>
  void for_each(F&& f) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, t] : map_) f(static_cast<const T&>(*t));
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::uint64_t, std::unique_ptr<T>> map_;
};

class ThreadGroup {
 public:
  ~ThreadGroup() { join_all(); }
  template <class F>
  void run(F&& f) {
    threads_.emplace_back([this, fn = std::forward<F>(f)]() mutable {
      try {
        fn();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
    });
  }
  void wait() {
    join_all();
    if (error_) {
      auto e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }

 private:
  void join_all() {
    for (auto& t : threads_)
      if (t.joinable()) t.join();
    threads_.clear();
  }
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::exception_ptr error_;
};

}  // namespace mgcd::par::detail
