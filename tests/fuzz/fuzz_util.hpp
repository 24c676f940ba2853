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

#include "mgcd/core/geometry.hpp"
#include "mgcd/dem/simulation.hpp"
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
  return (std::isnan(a) && std::isnan(b)) || std::signbit(a) == std::signbit(b) && a == b;
}

inline bool finite3(const dem::Vec3d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// Steps `sim` up to `steps` times: it ends in a finite state, or stops with an error (the
/// engine's refusal: a NaN, a runaway speed or overlap, a detector error). Never a silent NaN.
inline void check_steps_stay_finite(dem::Simulation& sim, int steps) {
  for (int k = 0; k < steps && !sim.status().finished(); ++k) (void)sim.step();
  if (sim.status().end == dem::RunEnd::kError) {
    MGCD_FUZZ_CHECK(!sim.status().message.empty(), "an error without a message");
    return;
  }
  const dem::ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    MGCD_FUZZ_CHECK(finite3(p.position[i]) && finite3(p.velocity[i]) && finite3(p.omega[i]) &&
                        std::isfinite(p.radius[i]),
                    "particle " + std::to_string(i) + " is not finite at step " +
                        std::to_string(sim.step_count()) + " and the run did not stop");
}

}  // namespace mgcd::fuzz
