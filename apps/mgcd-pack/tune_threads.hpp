#pragma once
// --tune-threads: the same window of steps at 1 .. P threads, timed, as a table on stdout
// (threads, steps/s, speedup, efficiency, state hash) with the recommended count: the fewest
// threads within 5 % of the best rate. The window starts at the scenario's start, or at a
// checkpoint (--resume: the state that matters, e.g. a settled bed, not the growing start); its
// length is --tune-steps or about two seconds of one thread. Then a stage profile of the same
// window at P threads projects the rate to 8, 16 and 64 threads (dem/step_profile.hpp: serial
// seconds, critical path, bytes per particle-step). The state hash after the window must be the
// same for every count (the engine is deterministic across thread counts), which makes the table
// a determinism check too. Writes no files.

#include <cstdint>
#include <string>

#include "mgcd/io/scenario.hpp"

namespace mgcd::apps {

struct TuneRequest {
  int max_threads = 0;        ///< P (0: all hardware threads).
  std::string resume;         ///< A checkpoint of this scenario to start from (empty: the start).
  std::uint64_t steps = 0;    ///< Timed steps per thread count (0: about two seconds' worth).
  bool projections = true;    ///< Also profile and project to more threads.
};

/// Returns the exit code.
[[nodiscard]] int tune_threads(const io::Scenario& scenario, const TuneRequest& request);

}  // namespace mgcd::apps
