#include "mgcd/core/parallel.hpp"

#include <algorithm>
#include <mutex>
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

// ---- the profiler (detail/region_profile.hpp) ----

namespace mgcd::par {

namespace {

const char*& current_label() noexcept {
  thread_local const char* label = nullptr;
  return label;
}

struct Recorder {
  std::mutex mutex;
  std::vector<ProfileEntry> entries;
  std::int64_t start = 0;

  RegionStats& of(const char* label) {
    const std::string name = label != nullptr ? label : "other";
    for (ProfileEntry& e : entries)
      if (e.label == name) return e.stats;
    entries.push_back({name, {}});
    return entries.back().stats;
  }
};
Recorder& recorder() {
  static Recorder r;
  return r;
}

}  // namespace

namespace detail {

std::atomic<bool>& profiling_flag() noexcept {
  static std::atomic<bool> on{false};
  return on;
}
int& region_depth() noexcept {
  thread_local int depth = 0;
  return depth;
}

Region::Region() noexcept : outer_(region_depth()++ == 0) {
  if (outer_) start_ = now_ns();
}

Region::~Region() {
  --region_depth();
  if (!outer_) return;
  const double wall = 1e-9 * static_cast<double>(now_ns() - start_);
  const std::uint64_t pieces = pieces_.load();
  Recorder& r = recorder();
  std::lock_guard<std::mutex> lock(r.mutex);
  RegionStats& s = r.of(current_label());
  ++s.calls;
  s.pieces += pieces;
  s.wall += wall;
  s.busy += 1e-9 * static_cast<double>(busy_.load());
  s.longest += 1e-9 * static_cast<double>(longest_.load());
  if (pieces <= 1) {
    ++s.single_calls;
    s.single += wall;
  }
}

void Region::add(std::int64_t ns) noexcept {
  busy_.fetch_add(ns, std::memory_order_relaxed);
  pieces_.fetch_add(1, std::memory_order_relaxed);
  std::int64_t seen = longest_.load(std::memory_order_relaxed);
  while (ns > seen && !longest_.compare_exchange_weak(seen, ns, std::memory_order_relaxed)) {
  }
}

}  // namespace detail

void profile_start() {
  Recorder& r = recorder();
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    r.entries.clear();
    r.start = detail::now_ns();
  }
  detail::charge_scope(nullptr);  // (not profiling yet: only sets this thread's mark)
  detail::profiling_flag().store(true);
}

ProfileReport profile_stop() {
  detail::profiling_flag().store(false);
  Recorder& r = recorder();
  std::lock_guard<std::mutex> lock(r.mutex);
  ProfileReport out;
  out.regions = r.entries;
  out.wall = 1e-9 * static_cast<double>(detail::now_ns() - r.start);
  return out;
}

namespace detail {
namespace {
std::int64_t& scope_mark() noexcept {
  thread_local std::int64_t mark = 0;
  return mark;
}
}  // namespace

// Charges the time since the last label change on this thread to `label` (exclusive scopes).
void charge_scope(const char* label) noexcept {
  const std::int64_t now = now_ns();
  std::int64_t& mark = scope_mark();
  if (profiling() && mark != 0 && region_depth() == 0) {
    Recorder& r = recorder();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.of(label).scope += 1e-9 * static_cast<double>(now - mark);
  }
  mark = now;
}
}  // namespace detail

ProfileLabel::ProfileLabel(const char* label) noexcept : previous_(current_label()) {
  if (detail::profiling()) detail::charge_scope(previous_);
  current_label() = label;
}
ProfileLabel::~ProfileLabel() {
  if (detail::profiling()) detail::charge_scope(current_label());
  current_label() = previous_;
}

}  // namespace mgcd::par
