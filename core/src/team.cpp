#include "mgcd/core/detail/team.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace mgcd::par::detail {

namespace {

inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

// How long a helper spins for the next call before it sleeps: the calls of one step come a few
// microseconds apart, a step's serial parts and its neighbour build (on the task scheduler)
// take longer.
constexpr std::chrono::microseconds kSpin{200};
// Polls of the pending count the caller makes before it sleeps (a few microseconds).
constexpr unsigned kCallerSpins = 4096;

thread_local bool in_piece = false;

class Team {
 public:
  ~Team() {
    stop_.store(true, std::memory_order_release);
    generation_.fetch_add(1 << 8, std::memory_order_release);
    generation_.notify_all();
    for (std::thread& t : helpers_) t.join();
  }

  void run(std::size_t count, std::size_t threads, PieceFn fn, void* context) {
    while (helpers_.size() + 1 < threads) {
      const std::size_t index = helpers_.size() + 1;
      helpers_.emplace_back([this, index] { helper(index); });
    }
    fn_ = fn;
    context_ = context;
    count_ = count;
    threads_ = threads;
    error_ = nullptr;
    pending_.store(threads - 1, std::memory_order_relaxed);
    // The call number and its thread count in one word: a helper left out of a call learns so
    // from the word alone and never reads the fields the next call may be rewriting.
    call_ += 1;
    generation_.store((call_ << 8) | threads, std::memory_order_release);
    generation_.notify_all();
    run_share(0);
    // Spin a little for the helpers, then sleep until the last one is done (it notifies): a
    // spinning caller on a busy or oversubscribed machine takes the core a helper needs.
    for (unsigned spin = 0;; ++spin) {
      const std::size_t left = pending_.load(std::memory_order_acquire);
      if (left == 0) break;
      if (spin < kCallerSpins)
        cpu_relax();
      else
        pending_.wait(left, std::memory_order_acquire);
    }
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void run_share(std::size_t t) {
    in_piece = true;
    for (std::size_t k = t; k < count_; k += threads_) {
      try {
        fn_(context_, k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
    in_piece = false;
  }

  void helper(std::size_t index) {
    std::uint64_t seen = 0;
    for (;;) {
      std::uint64_t g = generation_.load(std::memory_order_acquire);
      if (g == seen) {
        // Spin for the next call only while there is a core for every thread of the last one.
        const bool spin_ok = (seen & 0xFF) <= hardware_;
        const auto until = std::chrono::steady_clock::now() + kSpin;
        for (unsigned spin = 0; g == seen; ++spin) {
          if (spin_ok && ((spin & 255) != 255 || std::chrono::steady_clock::now() < until)) {
            cpu_relax();
          } else {
            generation_.wait(seen, std::memory_order_acquire);
          }
          g = generation_.load(std::memory_order_acquire);
        }
      }
      seen = g;
      if (stop_.load(std::memory_order_acquire)) return;
      if (index >= (g & 0xFF)) continue;  // not in this call
      run_share(index);
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
    }
  }

  const std::size_t hardware_ = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> helpers_;
  std::atomic<std::uint64_t> generation_{0};  ///< call << 8 | threads of the latest call.
  std::uint64_t call_ = 0;
  std::atomic<std::size_t> pending_{0};
  std::atomic<bool> stop_{false};
  // The call, written by the caller before the generation moves (release), read after (acquire).
  PieceFn fn_ = nullptr;
  void* context_ = nullptr;
  std::size_t count_ = 0;
  std::size_t threads_ = 1;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

Team& team() {
  static Team t;
  return t;
}

}  // namespace

void team_run(std::size_t count, std::size_t threads, PieceFn fn, void* context) {
  threads = std::min<std::size_t>({threads, count, 255});
  if (threads <= 1 || in_piece) {
    for (std::size_t k = 0; k < count; ++k) fn(context, k);
    return;
  }
  team().run(count, threads, fn, context);
}

}  // namespace mgcd::par::detail
