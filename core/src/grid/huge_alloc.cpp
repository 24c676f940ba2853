#include "grid/huge_alloc.hpp"

#include <cstdlib>
#include <cstring>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mgcd::detail {

namespace {
bool read_enabled() noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const char* off = std::getenv("MGCD_NO_HUGEPAGES");
  return off == nullptr || off[0] == '\0' || std::strcmp(off, "0") == 0;
#else
  return false;  // no madvise: plain allocation, nothing gained by the alignment
#endif
}
}  // namespace

bool huge_pages_enabled() noexcept {
  static const bool enabled = read_enabled();
  return enabled;
}

void* huge_allocate(std::size_t bytes) {
  const std::size_t len = huge_footprint(bytes);
  void* p = ::operator new (len, std::align_val_t{kHugePage});
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Before the first touch, so the first fault of each 2 MiB can take a huge page. The result
  // is ignored: where the kernel says no, this is ordinary memory.
  // Whole 2 MiB pages only: an unrounded tail (huge_footprint) stays in ordinary pages.
  const std::size_t advised = len / kHugePage * kHugePage;
  (void)::madvise(p, advised, MADV_HUGEPAGE);
#endif
  return p;
}

void huge_deallocate(void* p, std::size_t bytes) noexcept {
  ::operator delete (p, huge_footprint(bytes), std::align_val_t{kHugePage});
}

}  // namespace mgcd::detail
