#pragma once
// The creep rule (io::CreepRule; README "[run]"): has the bed stopped creeping? A bed of
// frictionless spheres keeps compacting slowly long after its kinetic energy has dropped, so a
// fixed step count or an energy threshold alone ends some beds early (Fig. 6's points crept by
// 0.002-0.011 over their last quarter). The energy condition reads the translational energy:
// with mu_pp = 0 nothing damps a sphere's spin (no tangential force, no torque, except on the
// floor), so the rotational energy left from the growing stage stays for good -- 9.3e-6 J per
// sphere in a 30,100-sphere binary bed, while the translational energy fell below 1e-6. The rule is judged on history.csv's rows as printed --
// the values a resumed run reads back are the values an uninterrupted run kept -- so a run ends
// at the same step however often it was stopped and resumed.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mgcd/io/scenario.hpp"

namespace mgcd::apps {

/// The columns of one history.csv row that the rule reads.
struct HistorySample {
  std::uint64_t step = 0;
  bool settling = false;
  double kinetic_translational = 0.0;  ///< (J) all particles' translational kinetic energy.
  double packing_density = 0.0;  ///< Eq. 17; 0 while the bed is below the plane.
};

/// Reads a history.csv row (history.hpp's columns). Throws std::invalid_argument on a row that
/// is not one.
[[nodiscard]] HistorySample parse_history_sample(std::string_view row);

/// What the rule needs besides the rows.
struct CreepContext {
  std::uint64_t growing_steps = 0;
  std::uint64_t settle_min_steps = 0;
  std::uint64_t history_interval = 0;  ///< The rows' spacing (steps).
  std::uint64_t particles = 0;
};

/// The message that ends the run when the last row shows a bed that has stopped creeping, else
/// nullopt (also while the rule is off). `rows` are in step order, the last one just written.
[[nodiscard]] std::optional<std::string> creep_settled(const std::vector<HistorySample>& rows,
                                                       const io::CreepRule& rule,
                                                       const CreepContext& ctx);

}  // namespace mgcd::apps
