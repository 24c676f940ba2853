#pragma once
// Shared by the mgcd-pack end-to-end tests: the program, small scenarios that run in well under
// a second, a process started in the background (for the signal tests), and readers for what a
// run folder holds.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "mgcd/io/vtk_series.hpp"
#include "run_program.hpp"
#include "scratch_dir.hpp"

namespace mgcd::test {

inline const std::string kPack = MGCD_PACK_EXE;

/// 300 spheres of R = 5 cm: grows for 4,000 steps, 6,000 in all; 7 frames, 3 checkpoints.
inline std::string tiny_scenario(const std::string& extra_run = "") {
  return "seed = 3\n[[species]]\nradius = 0.05\ncount = 300\n"
         "[run]\ngrowing_steps = 4000\ntotal_steps = 6000\n" + extra_run +
         "[measure]\nbelow_top = 0.1\n"
         "[output]\nframe_interval = 1000\ncheckpoint_interval = 2000\nprogress_interval = 0\n";
}

/// Long enough (15,000 steps) that a signal sent after the first frames lands mid-run; still
/// well under a second per run on two cores.
inline std::string signal_scenario() {
  return "seed = 5\n[[species]]\nradius = 0.05\ncount = 400\n"
         "[run]\ngrowing_steps = 5000\ntotal_steps = 15000\n"
         "[measure]\nbelow_top = 0.1\n"
         "[output]\nframe_interval = 500\ncheckpoint_interval = 1000\nprogress_interval = 0\n";
}

/// A failed run: exit code 2, exactly one line "mgcd-pack: error: ..." containing `says`.
inline void expect_pack_failure(const ProgramResult& r, const std::string& says) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string prefix = "mgcd-pack: error: ";
  EXPECT_EQ(r.err.compare(0, prefix.size(), prefix), 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << "expected '" << says << "' in: " << r.err;
}

/// A CSV file's rows split at commas (no quoting: mgcd-pack's CSV files have none).
inline std::vector<std::vector<std::string>> read_csv_rows(const std::filesystem::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::size_t start = 0;
    for (std::size_t c; (c = line.find(',', start)) != std::string::npos; start = c + 1)
      cells.push_back(line.substr(start, c - start));
    cells.push_back(line.substr(start));
    rows.push_back(std::move(cells));
  }
  return rows;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  return nlohmann::json::parse(read_file(p));
}

/// Every frame a .pvd lists exists and is a complete VTK XML file.
inline void expect_complete_series(const std::filesystem::path& dir) {
  const std::vector<io::SeriesEntry> frames = io::read_pvd(dir / "series.pvd");
  for (const io::SeriesEntry& e : frames) {
    const std::string text = read_file(dir / e.file);
    ASSERT_FALSE(text.empty()) << e.file;
    const std::string tail = text.substr(text.size() - std::min<std::size_t>(text.size(), 64));
    EXPECT_NE(tail.find("</VTKFile>"), std::string::npos) << e.file << " is not complete";
  }
}

/// A program started in the background; stdout/stderr go to files in `capture_dir`.
class Background {
 public:
  Background(const std::string& exe, const std::vector<std::string>& args,
             const std::filesystem::path& capture_dir)
      : out_(capture_dir / "bg_stdout.txt"), err_(capture_dir / "bg_stderr.txt") {
    std::vector<std::string> all = {exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start " + exe);
  }
  ~Background() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  /// Polls until `ready()` is true or the process ended; false on timeout or early exit.
  template <class Ready>
  bool wait_until(Ready&& ready, double timeout_s = 30.0) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
      if (ready()) return true;
      int status = 0;
      if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
        status_ = status;
        pid_ = -1;
        return ready();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }
  [[nodiscard]] bool running() const noexcept { return pid_ > 0; }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Waits for the end; returns the raw waitpid status.
  int wait() {
    if (pid_ > 0) {
      ::waitpid(pid_, &status_, 0);
      pid_ = -1;
    }
    return status_;
  }
  [[nodiscard]] std::string err() const { return read_file(err_); }

 private:
  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  int status_ = 0;
};

/// Frames listed in dir/series.pvd (0 while it does not exist or cannot be read yet).
inline std::size_t listed_frames(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir / "series.pvd", ec)) return 0;
  try {
    return io::read_pvd(dir / "series.pvd").size();
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace mgcd::test
