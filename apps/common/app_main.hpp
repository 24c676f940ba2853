#pragma once
// What the mgcd command-line programs share: the error convention (exactly one line on stderr,
// "<program>: error: <message>", exit code 2, for a bad command line as for a failed run), the
// thread-count rule (--threads, else MGCD_THREADS, else all cores) and the --force check.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mgcd::apps {

/// Exit code of every failure (0 is success; CLI11's own codes are not used).
inline constexpr int kExitError = 2;

/// A problem the program reports as it is: a bad option value, a refused overwrite.
class AppError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure another process of the same run reports (a run over MPI ranks: rank 0 prints the
/// one message): this process exits 2 without a line of its own.
class ReportedElsewhere : public std::exception {
 public:
  [[nodiscard]] const char* what() const noexcept override {
    return "an error reported by another process of the run";
  }
};

/// Prints "<program>: error: <message>" on one line (newlines in the message become spaces).
inline int report_error(std::string_view program, std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  std::fprintf(stderr, "%.*s: error: %s\n", static_cast<int>(program.size()), program.data(),
               message.c_str());
  return kExitError;
}

/// Parses the command line, then runs body() -> exit code. --help (and --version) print to
/// stdout and exit 0; every error, from CLI11 or from the body, becomes one line and exit 2.
template <class Body>
int run_main(std::string_view program, CLI::App& app, int argc, char** argv, Body&& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report_error(program, e.what());
  }
  try {
    return body();
  } catch (const ReportedElsewhere&) {
    return kExitError;
  } catch (const std::exception& e) {
    return report_error(program, e.what());
  }
}

/// Threads to allow: `cli` when the option was given, else $MGCD_THREADS, else 0 (all cores).
/// Throws AppError on a value that is not a positive integer.
inline int thread_count(bool given, int cli) {
  if (given) {
    if (cli < 1) throw AppError(fmt::format("--threads must be a positive integer (got {})", cli));
    return cli;
  }
  const char* env = std::getenv("MGCD_THREADS");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 1 || v > 1 << 20)
    throw AppError(fmt::format("MGCD_THREADS='{}' is not a positive integer", env));
  return static_cast<int>(v);
}

/// Throws AppError when `path` exists and --force was not given.
inline void check_overwrite(const std::filesystem::path& path, bool force, const char* option) {
  std::error_code ec;
  if (!force && std::filesystem::exists(std::filesystem::symlink_status(path, ec)))
    throw AppError(fmt::format("'{}' ({}) already exists; pass --force to overwrite it",
                               path.string(), option));
}

}  // namespace mgcd::apps
