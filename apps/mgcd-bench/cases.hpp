#pragma once
// The benchmark's workloads: the paper's Fig. 3 and Fig. 4 mixes, scaling in N, the size-ratio
// sweep and the thread sweep. Each case is seeded and deterministic (mgcd::workloads), so two
// runs measure the same boxes.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mgcd/core/workloads.hpp"

namespace mgcd::bench {

struct Case {
  std::string preset;      // fig3, fig4, scaling, ratio, threads
  std::string name;        // unique within the preset, e.g. "rho_b=0.1 N_s=1e6"
  std::string series;      // the curve a plot draws it on
  double x = 0.0;          // the plot's abscissa (N_s, W_s, N, ratio, threads)
  std::size_t n = 0;
  std::size_t n_big = 0, n_small = 0;
  double size_ratio = 1.0;
  double density = 0.0;    // sum of box volumes / domain volume
  int threads = 0;         // 0: the run's --threads
  std::function<workloads::Workload()> make;
};

struct PresetLimits {
  std::size_t max_n = 10'000'000;  // cases with more boxes are skipped
  int max_threads = 1;             // the thread sweep goes 1 .. max_threads
  bool quick = false;              // a few small cases per preset (CI smoke test)
};

/// Cases of a preset; throws std::invalid_argument for an unknown preset name.
std::vector<Case> make_cases(const std::string& preset, const PresetLimits& limits);

/// The presets, in the order `all` runs them.
const std::vector<std::string>& preset_names();

}  // namespace mgcd::bench
