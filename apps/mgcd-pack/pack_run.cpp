#include "pack_run.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "app_main.hpp"
#include "history.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/checkpoint.hpp"
#include "mgcd/io/scenario.hpp"
#include "mgcd/io/vtk_series.hpp"
#include "progress.hpp"
#include "signals.hpp"
#include "summary.hpp"
#include "tune_threads.hpp"

namespace mgcd::apps {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kCheckpointName = "checkpoint.bin";
constexpr const char* kSummaryName = "summary.json";
constexpr const char* kLevelsName = "levels.json";
constexpr const char* kHistoryName = "history.csv";

std::shared_ptr<spdlog::logger> make_logger(bool quiet) {
  auto log = spdlog::stderr_color_mt("mgcd-pack");
  log->set_pattern("[%T] %^%l%$: %v");
  log->set_level(quiet ? spdlog::level::warn : spdlog::level::info);
  return log;
}

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const bool eq = fs::equivalent(a, b, ec);
  return !ec && eq;
}

// With --force: the files an earlier mgcd-pack run left in `dir` (only those: other files stay).
void remove_previous_run(const fs::path& dir) {
  for (const char* name : {"series.pvd", "contacts.pvd", "box.vtu", kLevelsName, kSummaryName,
                           kCheckpointName, kHistoryName})
    fs::remove(dir / name);
  for (const auto& [sub, prefix] : {std::pair{"frames", "frame_"}, {"contacts", "contacts_"}}) {
    const fs::path d = dir / sub;
    if (!fs::is_directory(d)) continue;
    std::vector<fs::path> old;
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string f = e.path().filename().string();
      if (e.is_regular_file() && f.rfind(prefix, 0) == 0 && e.path().extension() == ".vtu")
        old.push_back(e.path());
    }
    for (const fs::path& f : old) fs::remove(f);
  }
}

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return fmt::format("signal {}", sig);
}

int resolve_threads(const PackOptions& o, const io::Scenario& sc) {
  const int t = thread_count(o.threads_given, o.threads);
  return t > 0 ? t : sc.threads;  // 0: all cores
}

}  // namespace

int run_pack(const PackOptions& o) {
  const io::Scenario sc = io::load_scenario(o.scenario);
  const int threads_wanted = resolve_threads(o, sc);
  if (o.tune_threads) return tune_threads(sc, TuneRequest{threads_wanted, o.resume, o.tune_steps});

  const par::ThreadLimit limit(threads_wanted);
  const int threads = par::max_threads();

  // --- everything checked before anything is written ---
  std::optional<io::Checkpoint> checkpoint;
  if (!o.resume.empty()) {
    checkpoint = io::load_checkpoint(o.resume);
    io::check_resume_hash(checkpoint->scenario_hash, sc, o.resume);
  }
  const fs::path out = o.out.empty() ? fs::path(sc.output.folder) : fs::path(o.out);
  std::error_code ec;
  const bool out_exists = fs::exists(fs::symlink_status(out, ec));
  if (out_exists && !fs::is_directory(out))
    throw AppError(fmt::format("output folder '{}' exists and is not a folder", out.string()));
  const bool out_used = out_exists && !fs::is_empty(out);
  // A run resumed from the checkpoint in its own folder continues that folder's series.
  const bool continue_here =
      checkpoint && out_exists && same_folder(fs::path(o.resume).parent_path().empty()
                                                  ? fs::path(".")
                                                  : fs::path(o.resume).parent_path(),
                                              out);
  if (out_used && !continue_here && !o.force)
    throw AppError(fmt::format(
        "output folder '{}' is not empty; pass --force to replace the run there, or choose "
        "another --out",
        out.string()));

  std::optional<dem::Simulation> sim_holder;
  try {
    if (checkpoint)
      sim_holder.emplace(sc.params, std::move(checkpoint->state));
    else
      sim_holder.emplace(sc.params, io::make_initial_state(sc));
  } catch (const std::invalid_argument& e) {
    throw AppError(fmt::format("'{}': {}", o.scenario, e.what()));
  }
  dem::Simulation& sim = *sim_holder;
  const std::uint64_t start_step = sim.step_count();

  // --- the run folder --- (from here on a signal stops the run cleanly)
  install_stop_handlers();
  if (out_used && !continue_here) remove_previous_run(out);
  fs::create_directories(out);
  // Temporary files of an earlier run of this folder that was killed mid-write (never listed,
  // never read: only clutter, as large as a checkpoint).
  for (const fs::path& d : {out, out / "frames", out / "contacts"})
    (void)io::remove_stale_temporaries(d);
  const auto log = make_logger(o.quiet);
  log->info("mgcd-pack {}: '{}' (scenario hash {}), {} particles, box {:.4g} x {:.4g} x {:.4g} m, "
            "{} thread{}, output '{}'",
            MGCD_VERSION, o.scenario, io::hash_hex(sc.physics_hash), sim.particles().size(),
            sim.box().lx, sim.box().ly, sim.box().height, threads, threads == 1 ? "" : "s",
            out.string());
  if (checkpoint) log->info("resuming from '{}' at step {}", o.resume, start_step);
  RunRecord rec;
  rec.threads = threads;
  rec.warnings = sim.warnings();
  if (checkpoint) rec.resumed_from = start_step;
  for (const std::string& w : sim.warnings()) log->warn("{}", w);

  io::VtuSeries series(out, sim.box(), io::SeriesOptions{sc.output.contacts, continue_here});
  const fs::path checkpoint_file = out / kCheckpointName;
  const fs::path levels_file = out / kLevelsName;
  bool levels_pending = true;
  auto write_levels = [&] {
    io::write_levels_json(levels_file, sim.detect_stats(), /*overwrite=*/true);
    levels_pending = false;
  };
  // The level plan of the spheres at their full size: the constructor's build when nothing
  // grows, else the first rebuild after the growing stage (earlier builds see radii near 0).
  const auto full_size = [&] { return sim.stage() != dem::Stage::kGrowing; };
  if (checkpoint && fs::exists(levels_file))
    levels_pending = false;
  else if (full_size() && sim.detect_stats().n > 0)
    write_levels();

  auto save = [&] {
    io::save_checkpoint(checkpoint_file, sim.state(), sc.physics_hash, /*overwrite=*/true);
    rec.checkpoint_step = sim.step_count();
    rec.checkpoint_file = checkpoint_file.string();
  };
  std::uint64_t last_frame_step = ~std::uint64_t{0};
  auto frame = [&] {
    series.write_frame(sim);
    last_frame_step = sim.step_count();
  };

  History history(out / kHistoryName, continue_here, start_step);
  const std::uint64_t hi = sc.output.history_interval;

  const std::uint64_t fi = sc.output.frame_interval;
  const std::uint64_t ci = sc.output.checkpoint_interval;
  // The first frame: step 0 of a fresh run, or the checkpoint's state in a new folder. A
  // continued series has its frames up to the checkpoint, except when the old run was killed
  // after saving the checkpoint of a frame step and before that frame was listed (the frame is
  // written in the background, the checkpoint right after it is handed over): write it again.
  if (fi > 0 && (!continue_here || (start_step % fi == 0 && !series.lists_frame_at(sim.time()))))
    frame();

  ProgressMeter progress(sc.output.progress_interval, start_step);
  sim.reset_seconds();
  const Clock::time_point t0 = Clock::now();
  double output_seconds = 0.0;
  int stop = 0;
  while (!sim.status().finished() && (stop = stop_signal()) == 0) {
    (void)sim.step();
    if (sim.status().end == dem::RunEnd::kError) break;
    const std::uint64_t k = sim.step_count();
    const bool finished = sim.status().finished();
    const Clock::time_point a = Clock::now();
    if (levels_pending && sim.last_step().rebuilt && full_size()) write_levels();
    if (hi > 0 && (finished || k % hi == 0)) history.record(sim, sc);
    if (!finished && fi > 0 && k % fi == 0) frame();
    if (!finished && ci > 0 && k % ci == 0) save();
    output_seconds += seconds(a, Clock::now());
    if (progress.due()) log->info("{}", progress.line(sim));
  }
  const Clock::time_point a = Clock::now();
  const dem::RunStatus status = sim.status();
  rec.steps_run = sim.step_count() - start_step;
  rec.stages = sim.seconds();

  int code = 0;
  if (status.end == dem::RunEnd::kError) {
    // Keep the last good checkpoint; list the frames written so far.
    series.flush();
    rec.end = std::string(dem::run_end_name(status.end));
    rec.end_message = status.message;
    code = kExitBlowUp;
  } else if (!status.finished()) {
    save();
    series.flush();
    rec.end = "interrupted";
    rec.end_message = fmt::format("stopped by {} at step {}", signal_name(stop), sim.step_count());
    code = kExitInterrupted + stop;
  } else {
    if (last_frame_step != sim.step_count()) frame();
    save();
    series.flush();
    rec.end = std::string(dem::run_end_name(status.end));
    rec.end_message = status.message;
  }
  if (levels_pending && sim.rebuilds() > 0 && sim.detect_stats().n > 0) write_levels();
  output_seconds += seconds(a, Clock::now());
  rec.exit_code = code;
  rec.wall_seconds = seconds(t0, Clock::now());
  rec.output_seconds = output_seconds;
  rec.frames = series.frames_written();
  write_summary(out / kSummaryName, summary_json(sim, sc, rec));

  const double pss = rec.wall_seconds > 0.0
                         ? static_cast<double>(sim.particles().size()) *
                               static_cast<double>(rec.steps_run) / rec.wall_seconds
                         : 0.0;
  if (code == kExitBlowUp) {
    log->flush();
    report_error("mgcd-pack",
                 fmt::format("the simulation blew up: {}. The outputs up to then are in '{}'{}",
                             status.message, out.string(),
                             rec.checkpoint_step
                                 ? fmt::format(" (last checkpoint: step {})", *rec.checkpoint_step)
                                 : std::string(" (no checkpoint was written)")));
    return code;
  }
  if (code != 0) {
    log->warn("{}: checkpoint at step {} in '{}'; continue with: mgcd-pack {} --resume {}",
              rec.end_message, sim.step_count(), checkpoint_file.string(), o.scenario,
              checkpoint_file.string());
    return code;
  }
  log->info("done: {} after {} steps ({} s simulated) in {}, {:.3g} particle-steps/s; {} frames; "
            "summary '{}'",
            rec.end_message, sim.step_count(), sim.time(), format_duration(rec.wall_seconds), pss,
            rec.frames, (out / kSummaryName).string());
  return 0;
}

}  // namespace mgcd::apps
