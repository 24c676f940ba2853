// mgcd-bench: the paper's Figs. 3 and 4, scaling in N, the size-ratio and thread sweeps, every
// mgcd method against the baselines and the off-the-shelf broad phases found at build time.
// Writes bench.csv and bench.json per preset; plot_bench.py draws them. See --help.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app_main.hpp"
#include "cases.hpp"
#include "mgcd/core/parallel.hpp"
#include "report.hpp"
#include "runner.hpp"

int main(int argc, char** argv) {
  using namespace mgcd::bench;
  CLI::App app{"mgcd-bench: time the contact detectors on the paper's workloads"};
  std::vector<std::string> presets;
  std::string out = "results/bench";
  int repeats = 6;
  int threads = 0;
  bool threads_given = false;
  double max_n = 1e7;
  bool quick = false, force = false;
  std::vector<std::string> methods = {"mgcd", "mgcd-single-insert", "nbs", "boxing"};
  app.add_option("presets", presets,
                 "fig3 | fig4 | scaling | ratio | threads | all (several may be given)")
      ->required();
  app.add_option("--out", out, "Results folder; each preset writes <out>/<preset>/bench.{csv,json}")
      ->capture_default_str();
  app.add_option("--repeats", repeats, "Calls per method and case: 1 cold + the rest warm (>= 2)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  auto* topt = app.add_option("--threads", threads, "Threads (default: $MGCD_THREADS, else all)");
  app.add_option("--max-n", max_n, "Skip cases with more boxes than this")->capture_default_str();
  app.add_option("--methods", methods,
                 "mgcd | mgcd-single-insert | nbs | boxing | brute | bullet | cgal")
      ->delimiter(',')
      ->capture_default_str();
  app.add_flag("--quick", quick, "A few small cases per preset (smoke test)");
  app.add_flag("--force", force, "Overwrite existing results");
  return mgcd::apps::run_main("mgcd-bench", app, argc, argv, [&]() -> int {
    threads_given = topt->count() > 0;
    threads = mgcd::apps::thread_count(threads_given, threads);
    if (presets.size() == 1 && presets[0] == "all") presets = preset_names();
    if (std::find(methods.begin(), methods.end(), "comparators") != methods.end()) {
      methods.erase(std::find(methods.begin(), methods.end(), "comparators"));
      for (auto& c : comparator_names()) methods.push_back(c);
    }
    PresetLimits limits;
    limits.max_n = static_cast<std::size_t>(max_n);
    limits.quick = quick;
    limits.max_threads = threads > 0 ? threads : mgcd::par::hardware_threads();
    RunOptions ro{methods, repeats, threads};
    RunContext ctx{MGCD_VERSION, mgcd::par::hardware_threads(), repeats, {}};
    for (int a = 0; a < argc; ++a) ctx.command += (a ? " " : "") + std::string(argv[a]);
    // Every preset name is checked before anything runs.
    std::vector<std::vector<Case>> all;
    for (const auto& p : presets) {
      try {
        all.push_back(make_cases(p, limits));
      } catch (const std::invalid_argument& e) {
        throw mgcd::apps::AppError(e.what());
      }
      mgcd::apps::check_overwrite(std::filesystem::path(out) / p / "bench.csv", force, "--out");
    }
    for (std::size_t k = 0; k < presets.size(); ++k) {
      std::vector<CaseResult> results;
      for (const Case& c : all[k]) {
        results.push_back(run_case(c, ro));
        print_case(results.back());
      }
      write_results(std::filesystem::path(out) / presets[k], results, ctx, force);
      std::fprintf(stderr, "mgcd-bench: %s -> %s/%s/bench.{csv,json}\n", presets[k].c_str(),
                   out.c_str(), presets[k].c_str());
    }
    return 0;
  });
}
