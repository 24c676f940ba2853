#include "tune_threads.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <vector>

#include "app_main.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/dem/step_profile.hpp"
#include "mgcd/io/checkpoint.hpp"
#include "pack_options.hpp"

namespace mgcd::apps {

namespace {

using Clock = std::chrono::steady_clock;

// Each thread count runs the same steps: untimed ones (first touches, the first neighbour
// builds, and the force cut's first probe: 2 x 26 steps on one piece and then split, longer
// by the build steps it leaves out, dem/src/cut_choice.hpp), then the timed window, sized from
// the 1-thread warm-up to take about kWindowSeconds unless the user names its length. (With 10
// warm-up steps the probe fell in the window: on a 120,400-sphere bed a 400-step window timed
// two threads at 1.16x one, 1,200-step windows at 1.6-1.7x.)
constexpr std::uint64_t kWarmSteps = 80;
constexpr double kWindowSeconds = 2.0;
constexpr std::uint64_t kMinWindow = 20;
constexpr std::uint64_t kMaxWindow = 20000;
constexpr double kRecommendWithin = 0.95;
constexpr int kProjectTo[] = {8, 16, 64};

struct Row {
  int threads = 0;
  double steps_per_second = 0.0;
  std::uint64_t hash = 0;
};

/// Where every window starts: the scenario's initial state, or a checkpoint's.
struct Start {
  std::optional<dem::InitialState> initial;
  std::optional<dem::SimulationState> state;
  std::uint64_t step = 0;

  [[nodiscard]] dem::Simulation make(const io::Scenario& sc) const {
    try {
      return state ? dem::Simulation(sc.params, *state) : dem::Simulation(sc.params, *initial);
    } catch (const std::invalid_argument& e) {
      throw AppError(fmt::format("'{}': {}", sc.source.string(), e.what()));
    }
  }
  [[nodiscard]] std::size_t particles() const {
    return state ? state->particles.size() : initial->position.size();
  }
};

Start make_start(const io::Scenario& sc, const std::string& resume) {
  Start s;
  if (resume.empty()) {
    s.initial = io::make_initial_state(sc);
    return s;
  }
  io::Checkpoint c = io::load_checkpoint(resume);
  io::check_resume_hash(c.scenario_hash, sc, resume);
  s.step = c.state.step;
  s.state = std::move(c.state);
  return s;
}

std::uint64_t pick_window(const io::Scenario& sc, const TuneRequest& rq, std::uint64_t left,
                          double per_step) {
  std::uint64_t window = rq.steps;
  if (window == 0) {
    const double want = per_step > 0.0 ? kWindowSeconds / per_step : static_cast<double>(kMaxWindow);
    window = static_cast<std::uint64_t>(
        std::clamp(want, static_cast<double>(kMinWindow), static_cast<double>(kMaxWindow)));
  }
  window = std::min(window, left);
  if (window == 0)
    throw AppError(fmt::format("'{}': run.total_steps = {} leaves no steps to time from step {}",
                               sc.source.string(), sc.params.total_steps,
                               sc.params.total_steps - left));
  return window;
}

void print_projections(const io::Scenario& sc, const Start& start, std::uint64_t warm,
                       std::uint64_t window, int p_max) {
  auto profile = [&](int threads, std::uint32_t pieces) {
    const par::ThreadLimit limit(threads);
    dem::Simulation sim = start.make(sc);
    (void)sim.run(warm);
    return dem::profile_steps(sim, window, pieces);
  };
  const dem::StepProfile one = profile(1, 1);
  // The split step's own profile: one piece per thread (the automatic cut may run one piece
  // where that was measured faster; the table above timed that choice).
  const dem::StepProfile measured = profile(p_max, static_cast<std::uint32_t>(p_max));
  std::vector<dem::Projection> projections;
  for (int q : kProjectTo)
    projections.push_back(dem::project(one, profile(p_max, static_cast<std::uint32_t>(q)), q));
  std::printf("\n%s", dem::format_profile(one, measured, projections).c_str());
}

}  // namespace

int tune_threads(const io::Scenario& sc, const TuneRequest& rq) {
  const int p_max = rq.max_threads > 0 ? rq.max_threads : par::hardware_threads();
  const Start start = make_start(sc, rq.resume);
  const std::uint64_t total = sc.params.total_steps;
  const std::uint64_t left = total > start.step ? total - start.step : 0;
  const std::uint64_t warm = std::min(kWarmSteps, left);
  std::uint64_t window = 0;
  std::vector<Row> rows;
  for (int p = 1; p <= p_max; ++p) {
    const par::ThreadLimit limit(p);
    dem::Simulation sim = start.make(sc);
    Clock::time_point t = Clock::now();
    (void)sim.run(warm);
    if (p == 1) {
      const double per_step = std::chrono::duration<double>(Clock::now() - t).count() /
                              static_cast<double>(std::max<std::uint64_t>(warm, 1));
      window = pick_window(sc, rq, left - warm, per_step);
    }
    t = Clock::now();
    const dem::RunStatus st = sim.run(window);
    const double s = std::chrono::duration<double>(Clock::now() - t).count();
    if (st.end == dem::RunEnd::kError) {
      report_error("mgcd-pack", fmt::format("the simulation blew up while tuning: {}", st.message));
      return kExitBlowUp;
    }
    rows.push_back(Row{par::max_threads(), s > 0.0 ? static_cast<double>(window) / s : 0.0,
                       dem::state_hash(sim.state())});
  }

  std::printf("mgcd-pack --tune-threads: '%s', %zu particles, %llu timed steps per thread count "
              "(after %llu warm-up steps from %s)\n",
              sc.source.string().c_str(), start.particles(),
              static_cast<unsigned long long>(window), static_cast<unsigned long long>(warm),
              rq.resume.empty() ? "the start"
                                : fmt::format("step {} of '{}'", start.step, rq.resume).c_str());
  std::printf("%7s %12s %8s %11s  %s\n", "threads", "steps/s", "speedup", "efficiency",
              "state_hash");
  const double base = rows.front().steps_per_second;
  double best = 0.0;
  for (const Row& r : rows) best = std::max(best, r.steps_per_second);
  int recommended = rows.front().threads;
  for (const Row& r : rows)
    if (r.steps_per_second >= kRecommendWithin * best) {
      recommended = r.threads;
      break;
    }
  for (const Row& r : rows) {
    const double speedup = base > 0.0 ? r.steps_per_second / base : 0.0;
    std::printf("%7d %12.1f %8.2f %10.0f%%  %s\n", r.threads, r.steps_per_second, speedup,
                100.0 * speedup / r.threads, io::hash_hex(r.hash).c_str());
  }
  std::printf("recommended: --threads %d (the fewest threads within %.0f%% of the best rate)\n",
              recommended, 100.0 * (1.0 - kRecommendWithin));
  std::fflush(stdout);
  for (const Row& r : rows)
    if (r.hash != rows.front().hash)
      throw AppError(fmt::format("the state after the window differs between 1 and {} threads "
                                 "(hash {} vs {}): the run is not deterministic across thread "
                                 "counts, please report this",
                                 r.threads, io::hash_hex(rows.front().hash), io::hash_hex(r.hash)));
  if (rq.projections) print_projections(sc, start, warm, window, p_max);
  std::fflush(stdout);
  return 0;
}

}  // namespace mgcd::apps
