#pragma once
/// Two levels of internal checks (STYLE habit 9), for bugs, not for bad input (bad input is an
/// error value: Status, RunStatus, io::Error).
///
///   MGCD_ASSERT(cond, message)  a cheap invariant (a slot in range, pairs sorted with i < j,
///       histories as long as the pair list). Compiled in when the build defines MGCD_ASSERTS=1
///       (CMake option MGCD_ASSERTS; the debug and asan presets set it), out otherwise: then
///       neither the condition nor the message is evaluated.
///   MGCD_VALIDATE  the expensive checks of a detector's whole output after every call
///       (validate.hpp, validate_output), compiled in by the CMake option of that name.
///
/// A failed check calls the assert handler with the condition, the message, the file and the
/// line. The default handler prints them to stderr and aborts; tests install one that throws.

#include <string>

namespace mgcd {

using AssertHandler = void (*)(const char* condition, const std::string& message, const char* file,
                               int line);

/// Installs `handler` (nullptr: the default) and returns the previous one. Not thread-safe: set
/// it before the work starts.
AssertHandler set_assert_handler(AssertHandler handler) noexcept;

/// True when this build compiles MGCD_ASSERT in.
[[nodiscard]] constexpr bool asserts_enabled() noexcept {
#if MGCD_ASSERTS
  return true;
#else
  return false;
#endif
}

namespace detail {
/// Calls the handler; aborts if it returns.
[[noreturn]] void assert_failed(const char* condition, const std::string& message, const char* file,
                                int line);
}  // namespace detail

}  // namespace mgcd

#if MGCD_ASSERTS
#define MGCD_ASSERT(cond, message)                                         \
  do {                                                                     \
    if (!(cond)) [[unlikely]]                                              \
      ::mgcd::detail::assert_failed(#cond, (message), __FILE__, __LINE__); \
  } while (false)
#else
#define MGCD_ASSERT(cond, message) \
  do {                             \
  } while (false)
#endif
