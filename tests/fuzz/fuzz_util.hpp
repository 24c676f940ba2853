#pragma once
// Shared by the fuzz targets: the input as text, the name every reader is given (its errors
// must name it), and property checks that abort -- libFuzzer reports an abort like a crash and
// saves the input.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "mgcd/io/error.hpp"

namespace mgcd::fuzz {

/// What the readers are told the input is called.
inline constexpr std::string_view kSource = "fuzz-input";

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

[[noreturn]] inline void property_failed(const char* what, const std::string& detail) {
  std::fprintf(stderr, "PROPERTY FAILED: %s\n  %s\n", what, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

#define MGCD_FUZZ_CHECK(cond, detail)                            \
  do {                                                           \
    if (!(cond)) ::mgcd::fuzz::property_failed(#cond, (detail)); \
  } while (false)

/// A refusal must name the input (or, `or_names`, the other file the problem is in).
inline void check_refusal(const io::Error& e, std::string_view or_names = {}) {
  const std::string_view m = e.what();
  MGCD_FUZZ_CHECK(m.find(kSource) != std::string_view::npos ||
                      (!or_names.empty() && m.find(or_names) != std::string_view::npos),
                  std::string(m));
}

/// Bitwise equal, or both NaN (a NaN's payload does not survive text).
inline bool same_double(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || (std::signbit(a) == std::signbit(b) && a == b);
}

}  // namespace mgcd::fuzz
