#include "mgcd/core/parallel.hpp"

#include <thread>

namespace mgcd::par {

#if MGCD_PARALLEL_TBB
namespace {
std::size_t clamp_threads(int n) {
  const int hw = oneapi::tbb::info::default_concurrency();
  return static_cast<std::size_t>(n <= 0 ? hw : n);
}
}  // namespace

ThreadLimit::ThreadLimit(int n)
    : control_(oneapi::tbb::global_control::max_allowed_parallelism, clamp_threads(n)) {}
ThreadLimit::~ThreadLimit() = default;

int max_threads() noexcept {
  const auto limit = oneapi::tbb::global_control::active_value(
      oneapi::tbb::global_control::max_allowed_parallelism);
  const int arena = oneapi::tbb::this_task_arena::max_concurrency();
  return static_cast<int>(limit) < arena ? static_cast<int>(limit) : arena;
}
bool serial_backend() noexcept { return false; }
#elif MGCD_PARALLEL_THREADS
namespace detail {
std::atomic<int>& thread_cap() {
  static std::atomic<int> cap{0};
  return cap;
}
int effective_threads() {
  const int cap = thread_cap().load();
  return cap > 0 ? cap : hardware_threads();
}
}  // namespace detail
ThreadLimit::ThreadLimit(int n) : previous_(detail::thread_cap().exchange(n > 0 ? n : 0)) {}
ThreadLimit::~ThreadLimit() { detail::thread_cap().store(previous_); }
int max_threads() noexcept { return detail::effective_threads(); }
bool serial_backend() noexcept { return false; }
#else
ThreadLimit::ThreadLimit(int) {}
ThreadLimit::~ThreadLimit() = default;
int max_threads() noexcept { return 1; }
bool serial_backend() noexcept { return true; }
#endif

int hardware_threads() noexcept {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

}  // namespace mgcd::par
