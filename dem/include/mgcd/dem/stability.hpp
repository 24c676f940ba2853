#pragma once
/// The time-step check (docs/architecture.md "Physics: the time step"): the contact duration t_c = pi sqrt(m_eff / k_n) of the
/// lightest pair should span at least 10 steps (20-50 is usual). The paper's dt = 1e-5 s gives
/// only ~4.5 steps for two 5 mm steel spheres, so the binary case triggers the warning.

#include <string>
#include <vector>

#include "mgcd/dem/params.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

/// t_c (s) of the lightest pair (the two lightest particles; a single particle: with the wall).
/// 0 for an empty store.
[[nodiscard]] double smallest_contact_time(const ParticleStore& p, double k_n);

/// One line per problem found (empty: none): dt > t_c / 10 for the lightest pair, with the
/// steps per contact and the largest dt that passes.
[[nodiscard]] std::vector<std::string> time_step_warnings(const ParticleStore& p,
                                                          const DemParams& params);

}  // namespace mgcd::dem
