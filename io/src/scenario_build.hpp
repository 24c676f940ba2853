#pragma once
// Internal: what parse_scenario does once every key is read — load the [initial] file, work out
// the density and the box, and take the physics hash.

#include "mgcd/io/scenario.hpp"

namespace mgcd::io::detail {

/// Loads sc.initial's file (if any), sets sc.params.density from it, fills sc.canonical and
/// sc.physics_hash. Throws Error naming the scenario or the initial file.
void finish_scenario(Scenario& sc);

}  // namespace mgcd::io::detail
