// mgcd-boxes: writes a seeded example or benchmark input for mgcd-detect from the shared
// workloads (core/include/mgcd/core/workloads.hpp), and prints the domain it used as
// xmin,ymin,zmin,xmax,ymax,zmax so that it can be passed on with mgcd-detect --domain.
//
// Sizes are cube sides in [1, ratio] (length unit arbitrary); the domain is the cube [0, L)^3
// with L chosen so that the volume density sum(s^3) / L^3 equals --density.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app_main.hpp"
#include "mgcd/core/validate.hpp"
#include "mgcd/core/workloads.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/domain_text.hpp"
#include "mgcd/io/files.hpp"

namespace {
using mgcd::apps::AppError;
namespace wl = mgcd::workloads;

constexpr const char* kProgram = "mgcd-boxes";
// Sizes and positions come from differently seeded streams, so that one --seed does not give
// correlated sizes and positions.
constexpr std::uint64_t kSizeStream = 0x9E3779B97F4A7C15ull;

struct Args {
  std::string workload, out, domain_out, periodic;
  std::size_t n = 0;
  double ratio = 10.0;
  double density = 0.1;
  std::uint64_t seed = 1;
  double exponent = 3.0;
  std::size_t n_big = 0;
  std::size_t clusters = 8;
  double spread = 0.05;
  bool force = false;
  bool quiet = false;
};

void add_options(CLI::App& app, Args& a) {
  app.add_option("--workload", a.workload, "monosize | bimodal | uniform | powerlaw | clustered")
      ->required();
  app.add_option("--n", a.n, "Number of boxes (>= 1)")->required();
  app.add_option("--ratio", a.ratio, "Size ratio: sides in [1, R] (bimodal: big side R, small 1)")
      ->capture_default_str();
  app.add_option("--density", a.density, "Volume density sum(s^3) / L^3 (> 0)")
      ->capture_default_str();
  app.add_option("--seed", a.seed, "Random seed")->capture_default_str();
  app.add_option("--exponent", a.exponent, "powerlaw, clustered: n(s) ~ s^-exponent (!= 1)")
      ->capture_default_str();
  app.add_option("--n-big", a.n_big, "bimodal: number of big boxes (default: n / 100, >= 1)");
  app.add_option("--clusters", a.clusters, "clustered: number of clusters")->capture_default_str();
  app.add_option("--spread", a.spread, "clustered: cluster spread as a fraction of L")
      ->capture_default_str();
  app.add_option("--periodic", a.periodic, "Periodic axes of the domain, e.g. xy");
  app.add_option("--out", a.out, "Output boxes: .csv or .npy")->required();
  app.add_option("--domain-out", a.domain_out, "Also write the domain line to this file");
  app.add_flag("--force", a.force, "Overwrite existing output files");
  app.add_flag("--quiet", a.quiet, "No summary line on stderr");
  app.set_version_flag("--version", MGCD_VERSION);
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

wl::Workload generate(const CLI::App& app, const Args& a, std::array<bool, 3> periodic) {
  const std::uint64_t size_seed = a.seed ^ kSizeStream;
  if (a.workload == "monosize")
    return wl::scatter(wl::monosize(a.n, 1.0), a.density, a.seed, periodic);
  if (a.workload == "bimodal") {
    const std::size_t n_big =
        app.count("--n-big") > 0 ? a.n_big : std::max<std::size_t>(1, a.n / 100);
    if (n_big > a.n) throw AppError(fmt::format("--n-big {} is larger than --n {}", n_big, a.n));
    return wl::scatter(wl::bimodal(n_big, a.ratio, a.n - n_big, 1.0), a.density, a.seed, periodic);
  }
  if (a.workload == "uniform")
    return wl::scatter(wl::uniform_sizes(a.n, 1.0, a.ratio, size_seed), a.density, a.seed,
                       periodic);
  if (a.workload == "powerlaw" || a.workload == "clustered") {
    if (!std::isfinite(a.exponent) || a.exponent == 1.0)
      throw AppError(fmt::format("--exponent must be finite and not 1 (got {})", a.exponent));
    std::vector<double> sides = wl::power_law(a.n, 1.0, a.ratio, a.exponent, size_seed);
    if (a.workload == "powerlaw") return wl::scatter(std::move(sides), a.density, a.seed, periodic);
    if (a.clusters < 1) throw AppError("--clusters must be at least 1");
    if (!positive_finite(a.spread))
      throw AppError(fmt::format("--spread must be a positive number (got {})", a.spread));
    wl::Workload w = wl::clustered(std::move(sides), a.density, a.clusters, a.spread, a.seed);
    // Clusters near a face spill over it; on a periodic axis such boxes are wrapped images.
    w.domain.periodic = periodic;
    return w;
  }
  throw AppError(fmt::format(
      "--workload '{}' is unknown (expected monosize, bimodal, uniform, powerlaw or clustered)",
      a.workload));
}

int run(const CLI::App& app, const Args& a) {
  if (a.n < 1) throw AppError("--n must be at least 1");
  if (!std::isfinite(a.ratio) || a.ratio < 1.0)
    throw AppError(fmt::format("--ratio must be a number >= 1 (got {})", a.ratio));
  if (!positive_finite(a.density))
    throw AppError(fmt::format("--density must be a positive number (got {})", a.density));
  const std::array<bool, 3> periodic = app.count("--periodic") > 0
                                           ? mgcd::io::parse_axes(a.periodic)
                                           : std::array<bool, 3>{false, false, false};
  (void)mgcd::io::format_of(a.out);
  mgcd::apps::check_overwrite(a.out, a.force, "--out");
  if (!a.domain_out.empty()) mgcd::apps::check_overwrite(a.domain_out, a.force, "--domain-out");

  const wl::Workload w = generate(app, a, periodic);
  if (w.domain.any_periodic()) {
    // Refuse inputs the detectors would refuse: boxes must be shorter than half the period.
    const mgcd::Status s = mgcd::validate_input(w.boxes, w.domain);
    if (!s.ok())
      throw AppError(
          fmt::format("the boxes do not fit the periodic domain: {} (use a larger "
                      "--n, a smaller --ratio or a lower --density)",
                      s.message));
  }
  const std::string line = mgcd::io::domain_bounds_string(w.domain);
  std::optional<mgcd::io::AtomicFile> domain_file;
  if (!a.domain_out.empty()) {
    domain_file.emplace(a.domain_out, a.force);
    domain_file->write(line + "\n");
    domain_file->finish();
  }
  mgcd::io::write_boxes(a.out, w.boxes, a.force);
  if (domain_file) domain_file->commit();
  std::printf("%s\n", line.c_str());
  if (!a.quiet)
    std::fprintf(stderr, "%s: wrote %zu %s boxes (ratio %g, density %g, seed %llu) to %s\n",
                 kProgram, w.boxes.size(), a.workload.c_str(), a.ratio, a.density,
                 static_cast<unsigned long long>(a.seed), a.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Writes a seeded set of cubes for mgcd-detect and prints the domain it used "
      "(xmin,ymin,zmin,xmax,ymax,zmax).",
      kProgram};
  Args args;
  add_options(app, args);
  return mgcd::apps::run_main(kProgram, app, argc, argv, [&] { return run(app, args); });
}
