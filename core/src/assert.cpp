#include "mgcd/core/assert.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace mgcd {

namespace {

void print_and_abort(const char* condition, const std::string& message, const char* file,
                     int line) {
  std::fprintf(stderr, "%s:%d: mgcd internal check failed: %s (%s)\n", file, line, message.c_str(),
               condition);
  std::abort();
}

std::atomic<AssertHandler> g_handler{&print_and_abort};

}  // namespace

AssertHandler set_assert_handler(AssertHandler handler) noexcept {
  return g_handler.exchange(handler != nullptr ? handler : &print_and_abort);
}

namespace detail {
void assert_failed(const char* condition, const std::string& message, const char* file, int line) {
  g_handler.load()(condition, message, file, line);
  std::abort();  // a handler that returns does not resume the broken code
}
}  // namespace detail

}  // namespace mgcd
