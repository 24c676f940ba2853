// mgcd-detect: every overlapping pair of a file of boxes, with the method, threads and domain
// given on the command line; optionally the detector's statistics as JSON. See --help.
//
// Order of work: every option is checked before the input is read, the input is read before
// the detector runs, and the outputs are written to temporary files and moved into place only
// when everything succeeded, so a failed run leaves no OUT or stats file behind.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app_main.hpp"
#include "detect_options.hpp"
#include "mgcd/core/detector.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/detect_report.hpp"
#include "mgcd/io/files.hpp"

namespace {
namespace fs = std::filesystem;
using mgcd::apps::AppError;

constexpr const char* kProgram = "mgcd-detect";

// Writes the pairs and (optionally) the stats document; on any failure neither is left behind.
void write_outputs(const mgcd::apps::DetectOptions& o, const mgcd::PairList& pairs,
                   const std::string& stats_json) {
  std::optional<mgcd::io::AtomicFile> stats;
  if (!o.stats.empty()) {
    stats.emplace(o.stats, o.force);
    stats->write(stats_json);
    stats->finish();
  }
  mgcd::io::write_pairs(o.pairs, pairs, o.force);
  if (stats) {
    try {
      stats->commit();
    } catch (...) {
      std::error_code ec;
      fs::remove(o.pairs, ec);
      throw;
    }
  }
}

int run(const mgcd::apps::DetectOptions& o) {
  const std::vector<mgcd::Aabb> boxes = mgcd::io::read_boxes(o.boxes);
  const mgcd::Domain domain = mgcd::apps::resolve_domain(o, boxes);

  const mgcd::par::ThreadLimit limit(o.threads);
  const int threads = mgcd::par::max_threads();
  const std::unique_ptr<mgcd::Detector> detector = mgcd::make_detector(o.method, o.detector);
  if (!detector) throw AppError("no detector for the chosen --method");

  mgcd::PairList pairs;
  mgcd::io::DetectRunInfo info;
  std::vector<mgcd::PhaseSeconds> warm;
  for (int run = 0; run < o.repeat; ++run) {
    const mgcd::Status status = detector->detect(boxes, domain, pairs);
    if (!status.ok()) throw AppError(fmt::format("'{}': {}", o.boxes, status.message));
    if (run == 0)
      info.cold = detector->stats().seconds;
    else
      warm.push_back(detector->stats().seconds);
  }
  const mgcd::DetectStats& stats = detector->stats();

  info.version = MGCD_VERSION;
  info.input = o.boxes;
  info.output = o.pairs;
  info.storage = mgcd::apps::storage_name(o.detector.storage);
  info.threads = threads;
  info.domain = domain;
  info.repeat = o.repeat;
  if (!warm.empty()) info.warm = mgcd::io::median_phases(warm);

  write_outputs(o, pairs,
                o.stats.empty() ? std::string() : mgcd::io::detect_stats_json(stats, info));
  if (!o.quiet)
    std::fprintf(stderr, "%s: %s\n", kProgram, mgcd::io::detect_summary(stats, info).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Finds every pair of overlapping axis-aligned boxes (closed intervals: touching boxes "
      "overlap) and writes them as (i, j), i < j, sorted.",
      kProgram};
  mgcd::apps::DetectArgs args;
  mgcd::apps::add_detect_options(app, args);
  return mgcd::apps::run_main(kProgram, app, argc, argv,
                              [&] { return run(mgcd::apps::check_detect_options(app, args)); });
}
