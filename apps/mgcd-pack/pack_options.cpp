#include "pack_options.hpp"

#include <fmt/format.h>

#include "app_main.hpp"

namespace mgcd::apps {

void add_pack_options(CLI::App& app, PackArgs& a) {
  app.add_option("scenario", a.scenario, "Scenario file (TOML; README lists every key)")
      ->required();
  app.add_option("--threads", a.threads,
                 "Threads (default: $MGCD_THREADS, else the scenario's threads, else all cores)");
  app.add_option("--out", a.out, "Output folder (default: the scenario's output.folder)");
  app.add_option("--resume", a.resume,
                 "Continue from a checkpoint (DIR/checkpoint.bin); the final state is bitwise "
                 "that of an uninterrupted run, for any thread count");
  app.add_flag("--force", a.force,
               "Write into a non-empty output folder, replacing an earlier run's files there");
  app.add_flag("--quiet", a.quiet, "No progress lines (warnings and errors still print)");
  app.add_flag("--tune-threads", a.tune_threads,
               "Time a window of the scenario at 1 .. P threads (from its start, or from the "
               "checkpoint given with --resume), print the table, the recommended count and a "
               "projection to 8, 16 and 64 threads; write nothing");
  app.add_option("--tune-steps", a.tune_steps,
                 "With --tune-threads: timed steps per thread count (default: about 2 s of one "
                 "thread)");
  app.add_option("--decomposition", a.decomposition,
                 "Under mpirun: the ranks' grid of bricks, PxQxR (P x Q x R = ranks) or auto "
                 "(the default: columns, z uncut); README \"On a cluster\"");
  app.add_option("--until", a.until,
                 "Stop at this step (before the scenario's end) with a checkpoint and exit 0: a "
                 "batch job's share of a long run; --resume goes on, bitwise as one run");
  app.footer(
      "Exit codes: 0 done (step limit or settled, or --until reached); 2 bad command line, "
      "scenario, checkpoint or "
      "output folder, or an I/O error; 3 the simulation blew up (outputs up to then are kept); "
      "130 / 143 stopped by SIGINT / SIGTERM after writing a checkpoint.");
}

PackOptions check_pack_options(const CLI::App& app, const PackArgs& a) {
  PackOptions o;
  o.scenario = a.scenario;
  o.threads_given = app.count("--threads") > 0;
  o.threads = a.threads;
  o.out = a.out;
  o.resume = a.resume;
  o.force = a.force;
  o.quiet = a.quiet;
  o.tune_threads = a.tune_threads;
  o.tune_steps = a.tune_steps;
  o.decomposition = a.decomposition;
  o.until = a.until;
  if (app.count("--until") > 0 && o.until == 0) throw AppError("--until must be at least 1");
  if (app.count("--until") > 0 && o.tune_threads)
    throw AppError("--tune-threads writes nothing; it takes no --until");
  if (app.count("--decomposition") > 0 && o.decomposition.empty())
    throw AppError("--decomposition must not be empty (PxQxR or auto)");
  if (app.count("--decomposition") > 0 && o.tune_threads)
    throw AppError("--tune-threads times one process; it takes no --decomposition");
  if (app.count("--out") > 0 && o.out.empty()) throw AppError("--out must not be empty");
  if (app.count("--resume") > 0 && o.resume.empty()) throw AppError("--resume must not be empty");
  if (app.count("--tune-steps") > 0 && !o.tune_threads)
    throw AppError("--tune-steps is an option of --tune-threads");
  if (app.count("--tune-steps") > 0 && o.tune_steps == 0)
    throw AppError("--tune-steps must be at least 1");
  return o;
}

}  // namespace mgcd::apps
