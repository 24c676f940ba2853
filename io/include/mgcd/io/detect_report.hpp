#pragma once
/// What mgcd-detect reports about a run: the --stats JSON document and the one-line summary.
/// Kept apart from the app so that their shape is tested like any other output format.
///
/// JSON keys: version, input, output, n, pairs, candidates, method, storage, threads, repeat,
/// domain {lo, hi, periodic}, levels [{cell_size, cell_edge, native, target, native_cells,
/// target_cells, entries, pairs}], seconds {cold, warm} (each {validate, bin, scan, merge,
/// total}; warm is null when there was one run), ns_per_object {cold, warm}, peak_bytes,
/// bytes_per_object (null when n = 0).

#include <optional>
#include <span>
#include <string>

#include "mgcd/core/detector.hpp"
#include "mgcd/core/domain.hpp"

namespace mgcd::io {

/// The context of a run, beyond what the detector's stats hold.
struct DetectRunInfo {
  std::string version;  ///< mgcd version.
  std::string input;    ///< Boxes file, as given on the command line.
  std::string output;   ///< Pairs file, as given.
  std::string storage;  ///< Cell storage: "sorted" or "hash".
  int threads = 1;      ///< Threads the detector was allowed.
  Domain domain;
  int repeat = 1;                    ///< Runs made on the same detector (K).
  PhaseSeconds cold;                 ///< Phase split of the first run (fresh buffers).
  std::optional<PhaseSeconds> warm;  ///< Median of runs 2..K per phase; empty when K = 1.
};

/// Per-phase median (the mean of the two middle values for an even count); zeros when empty.
[[nodiscard]] PhaseSeconds median_phases(std::span<const PhaseSeconds> runs);

/// The --stats document, pretty-printed, ending in a newline.
[[nodiscard]] std::string detect_stats_json(const DetectStats& stats, const DetectRunInfo& run);

/// One line, no newline: n, pairs, method, threads, the warm (else cold) time and ns/object.
[[nodiscard]] std::string detect_summary(const DetectStats& stats, const DetectRunInfo& run);

}  // namespace mgcd::io
