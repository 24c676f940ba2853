#pragma once
// The benchmark's outputs: one CSV row and one JSON object per (case, method), and the table
// printed on the terminal.

#include <filesystem>
#include <string>
#include <vector>

#include "runner.hpp"

namespace mgcd::bench {

struct RunContext {
  std::string version;
  int hardware_threads = 1;
  int repeats = 0;
  std::string command;
};

/// Writes bench.csv and bench.json into `dir` atomically (refusing to overwrite without force).
void write_results(const std::filesystem::path& dir, const std::vector<CaseResult>& results,
                   const RunContext& ctx, bool force);

/// One line per method of a case: warm and cold ns/object, pairs, bytes/object.
void print_case(const CaseResult& r);

}  // namespace mgcd::bench
