#pragma once
// The command line of mgcd-detect: the raw values CLI11 fills in, and their checked form.
// Every value is checked here, before any file is read, so that a typo costs no time.

#include <CLI/CLI.hpp>
#include <span>
#include <string>
#include <vector>

#include "mgcd/core/detector.hpp"
#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"

namespace mgcd::apps {

/// As typed.
struct DetectArgs {
  std::string boxes, pairs, stats;
  std::string method = "mgcd";
  std::string storage = "sorted";
  std::string domain, periodic, levels;
  int threads = 0;
  double level_ratio = LevelPlanOptions{}.ratio;
  int repeat = 1;
  bool force = false;
  bool quiet = false;
};

/// Checked.
struct DetectOptions {
  std::string boxes, pairs, stats;  ///< stats empty: no --stats.
  Method method = Method::kMultigrid;
  DetectorOptions detector;
  int threads = 0;  ///< 0: all cores.
  bool have_domain = false;
  Domain domain;  ///< Bounds and periodic axes, when have_domain.
  int repeat = 1;
  bool force = false;
  bool quiet = false;
};

void add_detect_options(CLI::App& app, DetectArgs& args);
/// Throws AppError (or io::Error) naming the bad option and value.
[[nodiscard]] DetectOptions check_detect_options(const CLI::App& app, const DetectArgs& args);
/// The --domain, or else the bounding box of the boxes with every axis open.
[[nodiscard]] Domain resolve_domain(const DetectOptions& options, std::span<const Aabb> boxes);
[[nodiscard]] const char* storage_name(CellStorage storage) noexcept;

}  // namespace mgcd::apps
