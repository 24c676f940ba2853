#pragma once
// Runs a built program the way a shell would, capturing its exit code, stdout and stderr (via
// files in a scratch folder, so that large outputs cannot block a pipe).

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "scratch_dir.hpp"

extern char** environ;

namespace mgcd::test {

struct ProgramResult {
  int exit_code = -1;  ///< -1 when the program died of a signal.
  std::string out;
  std::string err;
};

/// Runs `exe args...`, with `env` added to (or replacing entries of) this process's
/// environment; an empty value removes the variable.
inline ProgramResult run_program(const std::string& exe, const std::vector<std::string>& args,
                                 const std::filesystem::path& capture_dir,
                                 const std::map<std::string, std::string>& env = {}) {
  const std::filesystem::path out_path = capture_dir / "stdout.txt";
  const std::filesystem::path err_path = capture_dir / "stderr.txt";
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string s = *e;
    const std::string key = s.substr(0, s.find('='));
    if (env.count(key) == 0) env_strings.push_back(s);
  }
  for (const auto& [k, v] : env)
    if (!v.empty()) env_strings.push_back(k + "=" + v);

  std::vector<char*> argv, envp;
  std::vector<std::string> all = {exe};
  all.insert(all.end(), args.begin(), args.end());
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (std::string& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + exe + ": " + std::strerror(rc));
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) throw std::runtime_error("waitpid failed");
  ProgramResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out_path);
  r.err = read_file(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

}  // namespace mgcd::test
