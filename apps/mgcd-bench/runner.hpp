#pragma once
// Runs one benchmark case over every method: mgcd's detectors (reusing one detector object,
// so the first call is the cold figure and the median of the others the warm one) and, where
// built, the off-the-shelf comparators. Checks that every method found the same pair set.

#include <cstdint>
#include <string>
#include <vector>

#include "cases.hpp"
#include "mgcd/core/detector.hpp"

namespace mgcd::bench {

struct MethodRun {
  std::string method;
  std::string status = "ok";   // "ok", or why the method did not run ("refused: ...")
  std::string note;            // what the time means, e.g. "full detection from scratch"
  std::size_t pairs = 0;
  std::uint64_t pair_hash = 0;
  double cold = 0.0;                 // seconds, first call
  std::vector<double> warm;          // seconds, later calls
  PhaseSeconds cold_phases, warm_phases;  // warm: per-phase medians
  std::size_t peak_bytes = 0;
  std::size_t levels = 0;
  int threads = 1;

  [[nodiscard]] double warm_median() const;
};

struct CaseResult {
  Case info;
  std::vector<MethodRun> runs;
};

/// FNV-1a over the sorted pair list (i, j, shift): equal lists, equal hashes.
std::uint64_t hash_pairs(const PairList& pairs);

struct RunOptions {
  std::vector<std::string> methods;  // mgcd method names, and comparator names
  int repeats = 6;                   // calls per method: 1 cold + (repeats - 1) warm
  int threads = 0;                   // 0: all cores
};

/// Runs the case; throws std::runtime_error when two methods disagree on the pairs.
CaseResult run_case(const Case& c, const RunOptions& options);

/// Names of the comparators compiled into this build (Bullet, CGAL), possibly none.
std::vector<std::string> comparator_names();

}  // namespace mgcd::bench
