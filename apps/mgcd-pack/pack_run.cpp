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
#include "creep.hpp"
#include "history.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/checkpoint.hpp"
#include "mgcd/io/scenario.hpp"
#include "mgcd/io/vtk_series.hpp"
#include "pack_engine.hpp"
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

// Rank 0 (or the one process) logs; the other ranks of a run over MPI say nothing (rank 0
// prints the errors every rank agreed on).
std::shared_ptr<spdlog::logger> make_logger(bool quiet, bool root) {
  auto log = spdlog::stderr_color_mt("mgcd-pack");
  log->set_pattern("[%T] %^%l%$: %v");
  log->set_level(!root ? spdlog::level::off : quiet ? spdlog::level::warn : spdlog::level::info);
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
      const fs::path ext = e.path().extension();  // a run over ranks: pieces and their .pvtu
      if (e.is_regular_file() && f.rfind(prefix, 0) == 0 && (ext == ".vtu" || ext == ".pvtu"))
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

// --- before anything is written -------------------------------------------------------------

std::optional<io::Checkpoint> load_resume_checkpoint(const PackOptions& o, const io::Scenario& sc) {
  if (o.resume.empty()) return std::nullopt;
  io::Checkpoint c = io::load_checkpoint(o.resume);
  io::check_resume_hash(c.scenario_hash, sc, o.resume);
  return c;
}

// The output folder, and what may be done with it.
struct RunFolder {
  fs::path out;
  bool used = false;           ///< It exists and is not empty.
  bool continue_here = false;  ///< --resume from its own checkpoint: continue its series.
};

RunFolder check_run_folder(const PackOptions& o, const io::Scenario& sc, bool resuming) {
  RunFolder f;
  f.out = o.out.empty() ? fs::path(sc.output.folder) : fs::path(o.out);
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(f.out, ec));
  if (exists && !fs::is_directory(f.out))
    throw AppError(fmt::format("output folder '{}' exists and is not a folder", f.out.string()));
  f.used = exists && !fs::is_empty(f.out);
  const fs::path resume_dir = fs::path(o.resume).parent_path();
  f.continue_here =
      resuming && exists && same_folder(resume_dir.empty() ? fs::path(".") : resume_dir, f.out);
  if (f.used && !f.continue_here && !o.force)
    throw AppError(fmt::format(
        "output folder '{}' is not empty; pass --force to replace the run there, or choose "
        "another --out",
        f.out.string()));
  return f;
}

// The earlier run's file `name` (history.csv, summary.json) that a resumed run continues: its own
// folder's, or the checkpoint's folder's.
fs::path earlier_file(const PackOptions& o, const RunFolder& folder, bool resumed,
                      const char* name) {
  if (!resumed) return {};
  if (folder.continue_here) return folder.out / name;
  return fs::path(o.resume).parent_path() / name;
}

// --- the run: its outputs, their schedule, the finish -----------------------------------------

class PackRun {
 public:
  /// Sets up the run folder and its outputs (from here on a signal stops the run cleanly) and
  /// writes what a run starts with: levels.json when the spheres have their full size, the
  /// first frame. Collective (pack_engine.hpp).
  PackRun(const PackOptions& o, const io::Scenario& sc, const RunFolder& folder, RunGroup& group,
          PackEngine& engine, bool resumed)
      : o_(o),
        sc_(sc),
        out_(folder.out),
        group_(group),
        eng_(engine),
        sim_(engine.sim()),
        start_step_(sim_.step_count()),
        log_(make_logger(o.quiet, group.root())),
        progress_(sc.output.progress_interval, start_step_) {
    install_stop_handlers();
    // Rank 0 clears and creates the folder before any rank writes there.
    group_.together([&] {
      if (group_.root()) open_folder(folder);
    });
    group_.together([&] {
      series_.emplace(
          out_, sim_.box(),
          eng_.series_options(io::SeriesOptions{sc.output.contacts, folder.continue_here}));
      history_.emplace(out_ / kHistoryName, earlier_file(o, folder, resumed, kHistoryName),
                       start_step_);
    });
    const int threads = par::max_threads();
    log_->info(
        "mgcd-pack {}: '{}' (scenario hash {}), {} particles, box {:.4g} x {:.4g} x {:.4g} m, "
        "{}{} thread{}, output '{}'",
        MGCD_VERSION, o.scenario, io::hash_hex(sc.physics_hash), eng_.particles(), sim_.box().lx,
        sim_.box().ly, sim_.box().height,
        group_.size() > 1 ? fmt::format("{} ranks x ", group_.size()) : std::string(), threads,
        threads == 1 ? "" : "s", out_.string());
    if (resumed) log_->info("resuming from '{}' at step {}", o.resume, start_step_);
    rec_.threads = threads;
    rec_.warnings = eng_.warnings();
    // More threads asked for than this process may run on (its CPU affinity: mpirun's binding,
    // taskset, a container's cpuset): the parallel layer runs what it can, and says so.
    if (const int wanted = resolve_threads(o, sc); wanted > threads)
      rec_.warnings.push_back(fmt::format(
          "{} threads were asked for, but this process may run on {} CPU{} (its CPU affinity: "
          "mpirun's binding, taskset or a container's cpuset), so it runs {}; under mpirun give "
          "each rank its cores (--map-by slot:PE={}) or --bind-to none",
          wanted, threads, threads == 1 ? "" : "s", threads, wanted));
    if (resumed) {
      rec_.resumed_from = start_step_;
      rec_.earlier_wall_seconds =
          earlier_wall_seconds(earlier_file(o, folder, resumed, kSummaryName), start_step_);
    }
    for (const std::string& w : rec_.warnings) log_->warn("{}", w);
    if (resumed && fs::exists(out_ / kLevelsName))
      levels_pending_ = false;
    else if (full_size() && eng_.levels_ready())
      write_levels();
    // The first frame: step 0 of a fresh run, or the checkpoint's state in a new folder. A
    // continued series has its frames up to the checkpoint, except when the old run was killed
    // after saving the checkpoint of a frame step and before that frame was listed (the frame is
    // written in the background, the checkpoint right after it is handed over): write it again.
    const std::uint64_t fi = sc.output.frame_interval;
    if (fi > 0 &&
        (!folder.continue_here || (start_step_ % fi == 0 && !series_->lists_frame_at(sim_.time()))))
      frame();
  }

  /// Steps until the run ends or a signal stops it, with the outputs due after each step.
  void loop() {
    eng_.reset_seconds();
    t0_ = Clock::now();
    while (!sim_.status().finished() && !until_reached() &&
           (stop_ = group_.agree_stop(stop_signal())) == 0) {
      eng_.step();
      if (sim_.status().end == dem::RunEnd::kError) break;
      const Clock::time_point a = Clock::now();
      outputs_due();
      output_seconds_ += seconds(a, Clock::now());
      if (group_.root() && progress_.due()) log_->info("{}", progress_.line(sim_));
    }
  }

  /// The last outputs (frame, checkpoint, summary.json) and the closing message; the exit code.
  int finish() {
    const Clock::time_point a = Clock::now();
    const int code = final_outputs();
    if (levels_pending_ && sim_.rebuilds() > 0 && eng_.levels_ready()) write_levels();
    output_seconds_ += seconds(a, Clock::now());
    rec_.exit_code = code;
    rec_.wall_seconds = seconds(t0_, Clock::now());
    rec_.output_seconds = output_seconds_;
    rec_.frames = series_->frames_written();
    rec_.ranks = eng_.ranks_record();
    const dem::BedDensity bed = eng_.bed_density(sc_.measure.below_top);
    const dem::SimulationState* whole = eng_.whole_state();
    group_.together([&] {
      if (whole != nullptr)
        write_summary(out_ / kSummaryName, summary_json(sim_, *whole, bed, sc_, rec_));
    });
    if (group_.root()) report(code);
    return code;
  }

 private:
  // --until: the step it names is made (every rank sees the same step).
  [[nodiscard]] bool until_reached() const { return o_.until > 0 && sim_.step_count() >= o_.until; }

  // Clears an earlier run's files (with --force), creates the folder.
  void open_folder(const RunFolder& folder) const {
    if (folder.used && !folder.continue_here) remove_previous_run(out_);
    fs::create_directories(out_);
    // Temporary files of an earlier run of this folder that was killed mid-write (never listed,
    // never read: only clutter, as large as a checkpoint).
    for (const fs::path& d : {out_, out_ / "frames", out_ / "contacts"})
      (void)io::remove_stale_temporaries(d);
  }

  // The level plan of the spheres at their full size: the constructor's build when nothing
  // grows, else the first rebuild after the growing stage (earlier builds see radii near 0).
  [[nodiscard]] bool full_size() const { return sim_.stage() != dem::Stage::kGrowing; }
  // (A run over ranks: rank 0's detector, its owned and ghost particles.)
  void write_levels() {
    group_.together([&] {
      if (group_.root())
        io::write_levels_json(out_ / kLevelsName, sim_.detect_stats(), /*overwrite=*/true);
    });
    levels_pending_ = false;
  }
  // The whole state, by rank 0 (a run over ranks gathers it there): one format for any number
  // of ranks, resumable on any number.
  void save() {
    const fs::path file = out_ / kCheckpointName;
    const dem::SimulationState* whole = eng_.whole_state();
    group_.together([&] {
      if (whole != nullptr) io::save_checkpoint(file, *whole, sc_.physics_hash, /*overwrite=*/true);
    });
    rec_.checkpoint_step = sim_.step_count();
    rec_.checkpoint_file = file.string();
  }
  void frame() {
    eng_.write_frame(*series_, group_);
    last_frame_step_ = sim_.step_count();
  }
  void record_history() {
    const dem::BedDensity bed = eng_.bed_density(sc_.measure.below_top);
    group_.together([&] {
      if (group_.root()) history_->record(sim_, bed);
    });
  }

  // The schedule after a step: levels.json once, a history row every history_interval steps,
  // a frame every frame_interval, a checkpoint every checkpoint_interval (the last step's
  // frame and checkpoint are the finish's).
  void outputs_due() {
    const std::uint64_t k = sim_.step_count();
    bool finished = sim_.status().finished();
    const io::OutputSpec& out = sc_.output;
    if (levels_pending_ && sim_.last_step().rebuilt && full_size()) write_levels();
    if (out.history_interval > 0 && (finished || k % out.history_interval == 0)) {
      record_history();
      if (!finished) finished = stopped_creeping();
    }
    if (!finished && out.frame_interval > 0 && k % out.frame_interval == 0) frame();
    if (!finished && out.checkpoint_interval > 0 && k % out.checkpoint_interval == 0) save();
  }

  // The creep rule on the history row just written: ends the run as settled when it holds.
  // Collective: rank 0 has the rows and decides for every rank.
  bool stopped_creeping() {
    std::string why;  // "" : goes on
    if (group_.root()) {
      const CreepContext ctx{sc_.params.growing_steps, sc_.params.settle_min_steps,
                             sc_.output.history_interval, eng_.particles()};
      if (std::optional<std::string> w = creep_settled(history_->samples(), sc_.creep, ctx))
        why = w->empty() ? std::string("settled (creep rule)") : std::move(*w);
    }
    why = group_.from_root(std::move(why));
    if (why.empty()) return false;
    eng_.end_settled(std::move(why));
    return true;
  }

  // By how the run ended: a blow-up keeps the last good checkpoint and lists the frames so
  // far; a signal writes a checkpoint; a finished run its last frame and checkpoint.
  int final_outputs() {
    const dem::RunStatus& status = sim_.status();
    rec_.steps_run = sim_.step_count() - start_step_;
    rec_.stages = sim_.seconds();
    int code = 0;
    if (status.end == dem::RunEnd::kError) {
      rec_.end_message = status.message;
      code = kExitBlowUp;
    } else if (!status.finished() && stop_ == 0) {  // --until (no frame off the schedule)
      save();
      rec_.end_message = fmt::format("stopped at step {} (--until)", sim_.step_count());
    } else if (!status.finished()) {
      save();
      rec_.end_message =
          fmt::format("stopped by {} at step {}", signal_name(stop_), sim_.step_count());
      code = kExitInterrupted + stop_;
    } else {
      if (last_frame_step_ != sim_.step_count()) frame();
      save();
      rec_.end_message = status.message;
    }
    group_.together([&] { series_->flush(); });
    rec_.end = status.finished() ? std::string(dem::run_end_name(status.end))
               : stop_ == 0      ? "until"
                                 : "interrupted";
    return code;
  }

  void report(int code) const {
    const fs::path checkpoint_file = out_ / kCheckpointName;
    if (code == kExitBlowUp) {
      log_->flush();
      report_error("mgcd-pack",
                   fmt::format("the simulation blew up: {}. The outputs up to then are in '{}'{}",
                               sim_.status().message, out_.string(),
                               rec_.checkpoint_step ? fmt::format(" (last checkpoint: step {})",
                                                                  *rec_.checkpoint_step)
                                                    : std::string(" (no checkpoint was written)")));
    } else if (code != 0 || !sim_.status().finished()) {
      const std::string line =
          fmt::format("{}: checkpoint at step {} in '{}'; continue with: mgcd-pack {} --resume {}",
                      rec_.end_message, sim_.step_count(), checkpoint_file.string(), o_.scenario,
                      checkpoint_file.string());
      if (code != 0)
        log_->warn("{}", line);
      else
        log_->info("{}", line);
    } else {
      const double pss = rec_.wall_seconds > 0.0
                             ? static_cast<double>(eng_.particles()) *
                                   static_cast<double>(rec_.steps_run) / rec_.wall_seconds
                             : 0.0;
      log_->info(
          "done: {} after {} steps ({} s simulated) in {}, {:.3g} particle-steps/s; {} frames; "
          "summary '{}'",
          rec_.end_message, sim_.step_count(), sim_.time(), format_duration(rec_.wall_seconds), pss,
          rec_.frames, (out_ / kSummaryName).string());
    }
  }

  const PackOptions& o_;
  const io::Scenario& sc_;
  const fs::path out_;
  RunGroup& group_;
  PackEngine& eng_;
  const dem::Simulation& sim_;  ///< eng_.sim(): the run's figures
  const std::uint64_t start_step_;
  const std::shared_ptr<spdlog::logger> log_;
  RunRecord rec_;
  std::optional<io::VtuSeries> series_;
  std::optional<History> history_;
  ProgressMeter progress_;
  bool levels_pending_ = true;
  std::uint64_t last_frame_step_ = ~std::uint64_t{0};
  Clock::time_point t0_;
  double output_seconds_ = 0.0;
  int stop_ = 0;
};

// The run on the group's processes (every step collective: pack_engine.hpp).
int run_pack_on(RunGroup& group, const PackOptions& o) {
  io::Scenario sc;
  int threads_wanted = 0;
  group.together([&] {
    sc = io::load_scenario(o.scenario);
    threads_wanted = resolve_threads(o, sc);
    if (o.tune_threads && group.size() > 1)
      throw AppError("--tune-threads times one process: run it without mpirun");
  });
  if (o.tune_threads) return tune_threads(sc, TuneRequest{threads_wanted, o.resume, o.tune_steps});
  const par::ThreadLimit limit(threads_wanted);  // per rank
  // Everything that can be wrong with the input is checked before anything is written.
  std::optional<io::Checkpoint> checkpoint;
  RunFolder folder;
  group.together([&] {
    if (group.root()) checkpoint = load_resume_checkpoint(o, sc);
    folder = check_run_folder(o, sc, !o.resume.empty());
  });
  const std::unique_ptr<PackEngine> engine = start_engine(group, o, sc, checkpoint);
  // The run has its state now: the [initial] file's particles, which the scenario kept since it
  // was parsed (about 90 bytes a particle), are not read again.
  if (sc.initial) sc.initial->loaded = dem::InitialState{};
  group.together([&] {
    const std::uint64_t at = engine->sim().step_count();
    if (o.until > 0 && o.until <= at)
      throw AppError(fmt::format("--until {} is not after the start, step {}{}", o.until, at,
                                 o.resume.empty() ? "" : " of the checkpoint"));
  });
  PackRun run(o, sc, folder, group, *engine, !o.resume.empty());
  run.loop();
  return run.finish();
}

}  // namespace

int run_pack(const PackOptions& o) {
  const std::unique_ptr<RunGroup> group = open_group(o);
  try {
    return run_pack_on(*group, o);
  } catch (const ReportedElsewhere&) {
    throw;
  } catch (const std::exception& e) {
    group->fail_alone(e);  // a rank: reports and ends the job
    throw;
  }
}

}  // namespace mgcd::apps
