#pragma once
/// The parallel layer's profiler (internal to parallel.hpp; its public face is par::Profile and
/// par::ProfileLabel there). When on, every outermost parallel call records its wall time, the
/// thread-seconds spent inside its pieces, its longest piece (the call's critical path: its
/// pieces are independent) and its piece count, under the label its calling thread carries.
/// When off, a parallel call pays one relaxed atomic load.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace mgcd::par::detail {

std::atomic<bool>& profiling_flag() noexcept;
/// Parallel calls this thread is inside (its own, or the piece of another thread's it runs).
int& region_depth() noexcept;
inline bool profiling() noexcept { return profiling_flag().load(std::memory_order_relaxed); }

inline std::int64_t now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// One parallel call while profiling. Only the outermost call of a thread records (a call made
/// inside a piece is part of that piece's time).
class Region {
 public:
  Region() noexcept;
  ~Region();
  Region(const Region&) = delete;
  Region& operator=(const Region&) = delete;

  [[nodiscard]] bool outer() const noexcept { return outer_; }
  /// Runs piece(b, e) and, for an outermost call, adds its time.
  template <class F>
  void piece(F& f, std::size_t b, std::size_t e) {
    if (!outer_) {
      f(b, e);
      return;
    }
    const std::int64_t t0 = now_ns();
    ++region_depth();  // a call made inside the piece, on whichever thread, is not outermost
    f(b, e);
    --region_depth();
    add(now_ns() - t0);
  }
  /// As piece(), for a reduction's body: returns what it returns.
  template <class T, class Body>
  T piece_value(Body& body, std::size_t b, std::size_t e, T acc) {
    if (!outer_) return body(b, e, std::move(acc));
    const std::int64_t t0 = now_ns();
    ++region_depth();
    T out = body(b, e, std::move(acc));
    --region_depth();
    add(now_ns() - t0);
    return out;
  }

 private:
  void add(std::int64_t ns) noexcept;

  bool outer_ = false;
  std::int64_t start_ = 0;
  std::atomic<std::int64_t> busy_{0};
  std::atomic<std::int64_t> longest_{0};
  std::atomic<std::uint64_t> pieces_{0};
};

}  // namespace mgcd::par::detail
