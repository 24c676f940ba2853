#pragma once
// Allocator of the detectors' big internal buffers (cells, slots, keys, sort scratch, pair
// buffers): a request of at least 2 MiB gets memory aligned to 2 MiB, its size rounded up to a
// multiple of 2 MiB, and (Linux) madvise(MADV_HUGEPAGE) before anything touches it, so that
// with THP in "madvise" mode the kernel backs it with huge pages. A cold call then pays one
// fault per 2 MiB instead of one per 4 KiB (13-50 us each on some virtual machines). Smaller
// requests are plain ::operator new. The kernel may refuse huge pages: the memory is ordinary
// memory then, and a failing madvise is not an error.
//
// MGCD_NO_HUGEPAGES: set (to anything but "" or "0") in the environment, read once at the
// first big request, it turns this off for the process: every request is plain ::operator new,
// as std::allocator would do. Useful to measure the effect, or where huge pages are unwanted.
//
// Thread safety: allocate and deallocate may be called from any thread. Internal to mgcd::core.

#include <cstddef>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace mgcd::detail {

inline constexpr std::size_t kHugePage = std::size_t{1} << 21;

// Whether requests of at least kHugePage get huge-page memory in this process (Linux, and
// MGCD_NO_HUGEPAGES not set). Constant once read.
[[nodiscard]] bool huge_pages_enabled() noexcept;

// Does a request of `bytes` take the huge-page path?
[[nodiscard]] inline bool huge_request(std::size_t bytes) noexcept {
  return bytes >= kHugePage && huge_pages_enabled();
}

// Bytes reserved for a request of `bytes`. A big request is rounded up to whole 2 MiB pages when
// that wastes at most an eighth of it (the rounding is real memory once the tail's huge page is
// touched, so memory statistics count it); otherwise it is not rounded, and its tail short of a
// whole 2 MiB stays in ordinary pages (huge_allocate advises the whole 2 MiB pages only).
[[nodiscard]] inline std::size_t huge_footprint(std::size_t bytes) noexcept {
  if (!huge_request(bytes)) return bytes;
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  return rounded - bytes <= bytes / 8 ? rounded : bytes;
}

// The huge-page path: huge_footprint(bytes) bytes aligned to kHugePage, its whole 2 MiB pages
// advised. Throws
// std::bad_alloc. Release with huge_deallocate(p, bytes), the same `bytes`.
[[nodiscard]] void* huge_allocate(std::size_t bytes);
void huge_deallocate(void* p, std::size_t bytes) noexcept;

template <class T>
class HugeAlloc {
 public:
  using value_type = T;
  using is_always_equal = std::true_type;
  using propagate_on_container_move_assignment = std::true_type;

  HugeAlloc() noexcept = default;
  template <class U>
  HugeAlloc(const HugeAlloc<U>&) noexcept {}  // NOLINT: rebinding converts implicitly

  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (huge_request(bytes)) return static_cast<T*>(huge_allocate(bytes));
    if constexpr (kOverAligned)
      return static_cast<T*>(::operator new (bytes, std::align_val_t{alignof(T)}));
    else
      return static_cast<T*>(::operator new(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (huge_request(bytes))
      huge_deallocate(p, bytes);
    else if constexpr (kOverAligned)
      ::operator delete (p, bytes, std::align_val_t{alignof(T)});
    else
      ::operator delete(p, bytes);
  }

 private:
  static constexpr bool kOverAligned = alignof(T) > __STDCPP_DEFAULT_NEW_ALIGNMENT__;
};

template <class T, class U>
[[nodiscard]] constexpr bool operator==(const HugeAlloc<T>&, const HugeAlloc<U>&) noexcept {
  return true;
}

template <class T>
using HugeVector = std::vector<T, HugeAlloc<T>>;

// HugeAlloc whose resize() leaves new elements as the memory holds them (no value
// initialisation, so no pass that zeroes them): for buffers of implicit-lifetime types that are
// written before they are read, as the per-worker pair buffers (stores land at `count`, reads
// stop there) and the radix sort's scratch. A cold detector otherwise zeroed every pair buffer
// it grew, then wrote it: on small inputs that pass and its page faults were about a quarter of
// a call (tests/fuzz/fuzz_detect.cpp).
template <class T>
class HugeUninitAlloc : public HugeAlloc<T> {
 public:
  template <class U>
  struct rebind {
    using other = HugeUninitAlloc<U>;
  };
  HugeUninitAlloc() noexcept = default;
  template <class U>
  HugeUninitAlloc(const HugeUninitAlloc<U>&) noexcept {}  // NOLINT: rebinding converts implicitly

  // Default construction (resize) begins the element's lifetime and writes nothing.
  template <class U>
  void construct(U*) noexcept {
    static_assert(std::is_trivially_copyable_v<U> && std::is_trivially_destructible_v<U>);
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

template <class T, class U>
[[nodiscard]] constexpr bool operator==(const HugeUninitAlloc<T>&,
                                        const HugeUninitAlloc<U>&) noexcept {
  return true;
}

template <class T>
using HugeUninitVector = std::vector<T, HugeUninitAlloc<T>>;

// Memory held by a vector's capacity, as its allocator reserved it.
template <class T, class A>
[[nodiscard]] std::size_t capacity_bytes(const std::vector<T, A>& v) noexcept {
  const std::size_t bytes = v.capacity() * sizeof(T);
  if constexpr (std::is_base_of_v<HugeAlloc<T>, A>)
    return huge_footprint(bytes);
  else
    return bytes;
}

}  // namespace mgcd::detail
