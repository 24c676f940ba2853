#pragma once
// --tune-threads: the same short window of the scenario (from its start) at 1 .. P threads,
// timed, as a table on stdout (threads, steps/s, speedup, efficiency, state hash) with the
// recommended count: the fewest threads within 5 % of the best rate. The state hash after the
// window must be the same for every count (the engine is deterministic across thread counts),
// which makes the table a determinism check too. Writes no files.

#include "mgcd/io/scenario.hpp"

namespace mgcd::apps {

/// P = max_threads (0: all hardware threads). Returns the exit code.
[[nodiscard]] int tune_threads(const io::Scenario& scenario, int max_threads);

}  // namespace mgcd::apps
