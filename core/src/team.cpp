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
// Polls of the gate the caller makes, once every piece is claimed, before it sleeps (a few
// microseconds).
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
    if (next_.size() < threads) next_ = std::vector<Counter>(threads);
    for (std::size_t t = 0; t < threads; ++t) next_[t].j.store(0, std::memory_order_relaxed);
    fn_ = fn;
    context_ = context;
    count_ = count;
    threads_ = threads;
    error_ = nullptr;
    call_ += 1;
    // Open the call's gate (no helper in it yet), then publish the call. The call number and
    // its thread count in one word: a helper left out of a call learns so from the word alone.
    gate_.store((call_ & kCallMask) << kCallShift, std::memory_order_release);
    generation_.store((call_ << 8) | threads, std::memory_order_release);
    generation_.notify_all();
    run_share(0);
    // Every piece has been claimed: close the gate, so that a helper that has not come in yet
    // (asleep, or without a core) stays out, and wait for those inside. Spin a little, then
    // sleep until the last one leaves (it notifies): a spinning caller on a busy or
    // oversubscribed machine takes the core a helper needs.
    std::uint64_t g = gate_.fetch_or(kClosed, std::memory_order_acq_rel) | kClosed;
    for (unsigned spin = 0; (g & kInsideMask) != 0; ++spin) {
      if (spin < kCallerSpins)
        cpu_relax();
      else
        gate_.wait(g, std::memory_order_acquire);
      g = gate_.load(std::memory_order_acquire);
    }
    if (error_) std::rethrow_exception(error_);
  }

 private:
  // Thread t's own pieces first, in order; then the pieces of the other threads that have not
  // started yet (a thread that got no core, or woke late: on a shared machine a vCPU can be
  // away for a whole piece), so a late thread delays the call by at most the piece it is in.
  void run_share(std::size_t t) {
    in_piece = true;
    for (std::size_t v = 0; v < threads_; ++v) {
      const std::size_t home = (t + v) % threads_;
      for (;;) {
        const std::size_t j = next_[home].j.fetch_add(1, std::memory_order_relaxed);
        const std::size_t k = home + j * threads_;
        if (k >= count_) break;
        run_piece(k);
      }
    }
    in_piece = false;
  }

  // Joins call `call` while its gate is open (acquire: the call's fields are then visible).
  bool enter(std::uint64_t call) {
    std::uint64_t g = gate_.load(std::memory_order_acquire);
    for (;;) {
      if ((g >> kCallShift) != (call & kCallMask) || (g & kClosed) != 0) return false;
      if (gate_.compare_exchange_weak(g, g + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire))
        return true;
    }
  }

  void run_piece(std::size_t k) {
    try {
      fn_(context_, k);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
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
      if (!enter(g >> 8)) continue;       // the call was over before this helper came
      run_share(index);
      const std::uint64_t before = gate_.fetch_sub(1, std::memory_order_acq_rel);
      if ((before & kClosed) != 0 && (before & kInsideMask) == 1) gate_.notify_one();
    }
  }

  // The next of thread t's pieces (t + j T) to be claimed; its own line each, as every thread
  // claims from it.
  struct alignas(64) Counter {
    std::atomic<std::size_t> j{0};
  };

  const std::size_t hardware_ = std::max(1u, std::thread::hardware_concurrency());
  std::vector<Counter> next_;
  std::vector<std::thread> helpers_;
  std::atomic<std::uint64_t> generation_{0};  ///< call << 8 | threads of the latest call.
  std::uint64_t call_ = 0;
  // The gate of the current call: its number (low 32 bits) << 32 | closed << 31 | helpers inside.
  static constexpr unsigned kCallShift = 32;
  static constexpr std::uint64_t kCallMask = 0xFFFFFFFFu;
  static constexpr std::uint64_t kClosed = std::uint64_t{1} << 31;
  static constexpr std::uint64_t kInsideMask = kClosed - 1;
  std::atomic<std::uint64_t> gate_{0};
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
