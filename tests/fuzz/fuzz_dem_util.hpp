#pragma once
// Shared by the fuzz targets of the DEM's run files (mgcd::io): finite vectors, and the check
// that a state the readers accepted runs a few steps to a finite state or stops with an error.

#include <cmath>
#include <string>

#include "fuzz_util.hpp"
#include "mgcd/dem/simulation.hpp"

namespace mgcd::fuzz {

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
