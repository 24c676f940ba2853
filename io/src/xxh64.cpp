#include "xxh64.hpp"

// libxxhash in its header-only mode: nothing to link, for us or for a consumer of the installed
// static library. This file alone includes it, and is compiled without -Warray-bounds
// (io/CMakeLists.txt): GCC 12 reports reads before the buffer on xxHash's inlined tail loops,
// on paths that the length checks rule out.
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace mgcd::io::detail {

struct Xxh64::State {
  XXH64_state_t s;
};

Xxh64::Xxh64() : state_(std::make_unique<State>()) { XXH64_reset(&state_->s, 0); }
Xxh64::~Xxh64() = default;
Xxh64::Xxh64(Xxh64&&) noexcept = default;
Xxh64& Xxh64::operator=(Xxh64&&) noexcept = default;

void Xxh64::update(const void* data, std::size_t bytes) noexcept {
  XXH64_update(&state_->s, data, bytes);
}

std::uint64_t Xxh64::digest() const noexcept { return XXH64_digest(&state_->s); }

}  // namespace mgcd::io::detail
