#pragma once
// Internal: what parse_scenario does once every key is read — read the [initial] file, set the
// run's density, and take the physics hash.

#include "mgcd/io/scenario.hpp"

namespace mgcd::io::detail {

/// Reads sc.initial's file (if any) into sc.initial->loaded, sets sc.params.density (the one
/// place that does), fills sc.canonical and sc.physics_hash. Throws Error naming the scenario
/// or the initial file.
void finish_scenario(Scenario& sc);

/// "fixed", "uniform" or "lognormal": the key's value in a scenario file.
[[nodiscard]] const char* distribution_name(RadiusDistribution d);

}  // namespace mgcd::io::detail
