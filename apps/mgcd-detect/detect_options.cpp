#include "detect_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <system_error>

#include "app_main.hpp"
#include "mgcd/core/level_plan.hpp"
#include "mgcd/io/domain_text.hpp"
#include "mgcd/io/files.hpp"

namespace mgcd::apps {
namespace {
namespace fs = std::filesystem;

std::vector<double> parse_levels(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string f = text.substr(start, comma == std::string::npos ? comma : comma - start);
    double v = 0.0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    if (f.empty() || r.ec != std::errc{} || r.ptr != f.data() + f.size())
      throw AppError(fmt::format("--levels '{}': '{}' is not a number", text, f));
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  if (fs::equivalent(a, b, ea)) return true;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  return !ea && !eb && ca == cb;
}
}  // namespace

void add_detect_options(CLI::App& app, DetectArgs& a) {
  app.add_option("--boxes", a.boxes,
                 "Input boxes: .csv (header xmin,ymin,zmin,xmax,ymax,zmax) "
                 "or .npy (float64, shape (N, 6))")
      ->required();
  app.add_option("--pairs", a.pairs, "Output pairs: .csv (header i,j) or .npy (int64, (P, 2))")
      ->required();
  app.add_option("--method", a.method, "mgcd | mgcd-single-insert | nbs | boxing | brute")
      ->capture_default_str();
  app.add_option("--storage", a.storage, "Cell storage: sorted | hash")->capture_default_str();
  app.add_option("--threads", a.threads, "Threads (default: $MGCD_THREADS, else all cores)");
  app.add_option("--domain", a.domain,
                 "xmin,ymin,zmin,xmax,ymax,zmax (default: the boxes' bounding box, open)");
  app.add_option("--periodic", a.periodic, "Periodic axes, e.g. xy (needs --domain)");
  app.add_option("--level-ratio", a.level_ratio, "Geometric ratio of automatic level sizes (> 1)")
      ->capture_default_str();
  app.add_option("--levels", a.levels,
                 "Explicit level thresholds T1,T2,... (decreasing; overrides --level-ratio)");
  app.add_option("--repeat", a.repeat,
                 "Run K times on one detector; stats report the first (cold) and the median "
                 "of the others (warm)")
      ->capture_default_str();
  app.add_option("--stats", a.stats, "Write detector statistics as JSON to this file");
  app.add_flag("--force", a.force, "Overwrite existing output files");
  app.add_flag("--quiet", a.quiet, "No summary line on stderr");
  app.set_version_flag("--version", MGCD_VERSION);
}

DetectOptions check_detect_options(const CLI::App& app, const DetectArgs& a) {
  DetectOptions o;
  o.boxes = a.boxes;
  o.pairs = a.pairs;
  o.stats = a.stats;
  o.force = a.force;
  o.quiet = a.quiet;
  if (!parse_method(a.method, o.method))
    throw AppError(
        fmt::format("--method '{}' is unknown (expected mgcd, mgcd-single-insert, "
                    "nbs, boxing or brute)",
                    a.method));
  if (a.storage == "sorted")
    o.detector.storage = CellStorage::kSorted;
  else if (a.storage == "hash")
    o.detector.storage = CellStorage::kHash;
  else
    throw AppError(fmt::format("--storage '{}' is unknown (expected sorted or hash)", a.storage));
  o.threads = thread_count(app.count("--threads") > 0, a.threads);
  o.detector.plan.ratio = a.level_ratio;
  if (!a.levels.empty()) o.detector.plan.thresholds = parse_levels(a.levels);
  if (const std::string why = check_level_plan_options(o.detector.plan); !why.empty())
    throw AppError(fmt::format("{}: {}", a.levels.empty() ? "--level-ratio" : "--levels", why));
  if (a.repeat < 1)
    throw AppError(fmt::format("--repeat must be a positive integer (got {})", a.repeat));
  o.repeat = a.repeat;
  if (!a.domain.empty()) {
    o.domain = io::parse_domain_bounds(a.domain);
    o.have_domain = true;
  } else if (app.count("--domain") > 0) {
    throw AppError("--domain is empty (expected xmin,ymin,zmin,xmax,ymax,zmax)");
  }
  if (app.count("--periodic") > 0) {
    if (!o.have_domain)
      throw AppError("--periodic needs --domain: the periods are the domain's extents");
    o.domain.periodic = io::parse_axes(a.periodic);
    for (int k = 0; k < 3; ++k)
      if (o.domain.periodic[k] && !(o.domain.hi[k] > o.domain.lo[k]))
        throw AppError(
            fmt::format("--domain '{}': periodic axis {} needs min < max", a.domain, "xyz"[k]));
  }
  // File names: known extensions, distinct files, nothing overwritten without --force.
  (void)io::format_of(o.boxes);
  (void)io::format_of(o.pairs);
  if (same_file(o.boxes, o.pairs)) throw AppError("--pairs names the input file (--boxes)");
  check_overwrite(o.pairs, o.force, "--pairs");
  if (!o.stats.empty()) {
    if (same_file(o.stats, o.pairs) || same_file(o.stats, o.boxes))
      throw AppError("--stats must name a file other than --boxes and --pairs");
    check_overwrite(o.stats, o.force, "--stats");
  }
  return o;
}

Domain resolve_domain(const DetectOptions& o, std::span<const Aabb> boxes) {
  return o.have_domain ? o.domain : Domain::bounding(boxes);
}

const char* storage_name(CellStorage storage) noexcept {
  return storage == CellStorage::kHash ? "hash" : "sorted";
}

}  // namespace mgcd::apps
