#pragma once
// The command line of mgcd-pack: raw values as CLI11 fills them in, and their checked form.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace mgcd::apps {

struct PackArgs {
  std::string scenario;
  int threads = 0;
  std::string out;
  std::string resume;
  bool force = false;
  bool quiet = false;
  bool tune_threads = false;
  std::uint64_t tune_steps = 0;
  std::string decomposition;
  std::uint64_t until = 0;
};

struct PackOptions {
  std::string scenario;
  bool threads_given = false;
  int threads = 0;     ///< As given with --threads (checked by thread_count()).
  std::string out;     ///< Empty: the scenario's output.folder.
  std::string resume;  ///< Empty: a fresh run.
  bool force = false;
  bool quiet = false;
  bool tune_threads = false;
  std::uint64_t tune_steps = 0;  ///< --tune-steps (0: about two seconds of one thread).
  /// --decomposition as given ("PxQxR" or "auto"; empty: not given, auto under mpirun).
  std::string decomposition;
  /// --until: stop at this step with a checkpoint (0: not given; run to the scenario's end).
  std::uint64_t until = 0;
};

void add_pack_options(CLI::App& app, PackArgs& args);
/// Throws AppError naming the bad option.
[[nodiscard]] PackOptions check_pack_options(const CLI::App& app, const PackArgs& args);

/// Exit codes besides 0 (success) and kExitError (2: bad command line, scenario, checkpoint or
/// output folder; an I/O failure).
inline constexpr int kExitBlowUp = 3;         ///< The simulation stopped with RunEnd::kError.
inline constexpr int kExitInterrupted = 128;  ///< + the signal number: 130 SIGINT, 143 SIGTERM.

}  // namespace mgcd::apps
