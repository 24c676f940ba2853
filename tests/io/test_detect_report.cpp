#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mgcd/io/detect_report.hpp"

namespace {
mgcd::PhaseSeconds phases(double t) { return {t, 2 * t, 3 * t, 4 * t, 10 * t}; }

mgcd::DetectStats example_stats() {
  mgcd::DetectStats s;
  s.method = "mgcd";
  s.n = 1000;
  s.pairs = 321;
  s.candidates = 5000;
  s.peak_bytes = 48000;
  mgcd::LevelStats l;
  l.cell_size = 2.5;
  l.cell_edge = {2.5, 2.5, 3.0};
  l.native = 10;
  l.target = 1000;
  l.native_cells = 9;
  l.target_cells = 400;
  l.entries = 1000;
  l.pairs = 21;
  s.levels = {l, l};
  s.levels[1].native = 990;
  return s;
}
}  // namespace

TEST(DetectReport, MedianPerPhase) {
  const std::vector<mgcd::PhaseSeconds> odd = {phases(3), phases(1), phases(2)};
  EXPECT_DOUBLE_EQ(mgcd::io::median_phases(odd).total, 20.0);
  EXPECT_DOUBLE_EQ(mgcd::io::median_phases(odd).bin, 4.0);
  std::vector<mgcd::PhaseSeconds> even = {phases(1), phases(4)};
  even[1].scan = 0.0;  // phases are medians on their own, not taken from one run
  const mgcd::PhaseSeconds m = mgcd::io::median_phases(even);
  EXPECT_DOUBLE_EQ(m.total, 25.0);
  EXPECT_DOUBLE_EQ(m.scan, 1.5);
  EXPECT_DOUBLE_EQ(mgcd::io::median_phases({}).total, 0.0);
}

TEST(DetectReport, StatsJsonHasEveryKey) {
  mgcd::io::DetectRunInfo run;
  run.version = "9.9.9";
  run.input = "b.csv";
  run.output = "p.npy";
  run.storage = "hash";
  run.threads = 2;
  run.domain.lo = {0, 0, 0};
  run.domain.hi = {10, 10, 10};
  run.domain.periodic = {true, false, true};
  run.repeat = 3;
  run.cold = phases(1);
  run.warm = phases(0.5);
  const auto j = nlohmann::json::parse(mgcd::io::detect_stats_json(example_stats(), run));
  for (const char* key :
       {"version", "input", "output", "n", "pairs", "candidates", "method", "storage", "threads",
        "repeat", "domain", "levels", "seconds", "ns_per_object", "peak_bytes", "bytes_per_object"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["version"], "9.9.9");
  EXPECT_EQ(j["n"], 1000);
  EXPECT_EQ(j["pairs"], 321);
  EXPECT_EQ(j["storage"], "hash");
  EXPECT_EQ(j["domain"]["periodic"], nlohmann::json::parse("[true, false, true]"));
  EXPECT_EQ(j["domain"]["hi"][1], 10.0);
  ASSERT_EQ(j["levels"].size(), 2u);
  for (const char* key : {"cell_size", "cell_edge", "native", "target", "native_cells",
                          "target_cells", "entries", "pairs"})
    EXPECT_TRUE(j["levels"][0].contains(key)) << key;
  EXPECT_EQ(j["levels"][1]["native"], 990);
  EXPECT_EQ(j["levels"][0]["cell_edge"][2], 3.0);
  for (const char* phase : {"validate", "bin", "scan", "merge", "total"}) {
    EXPECT_TRUE(j["seconds"]["cold"].contains(phase)) << phase;
    EXPECT_TRUE(j["seconds"]["warm"].contains(phase)) << phase;
  }
  EXPECT_DOUBLE_EQ(j["seconds"]["warm"]["total"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["ns_per_object"]["cold"].get<double>(), 1e7);
  EXPECT_DOUBLE_EQ(j["bytes_per_object"].get<double>(), 48.0);

  run.warm.reset();
  run.repeat = 1;
  const auto cold_only = nlohmann::json::parse(mgcd::io::detect_stats_json(example_stats(), run));
  EXPECT_TRUE(cold_only["seconds"]["warm"].is_null());
  EXPECT_TRUE(cold_only["ns_per_object"]["warm"].is_null());
}

TEST(DetectReport, SummaryIsOneLineWithTheFigures) {
  mgcd::io::DetectRunInfo run;
  run.threads = 2;
  run.repeat = 5;
  run.cold = phases(0.01);
  run.warm = phases(0.002);
  const std::string s = mgcd::io::detect_summary(example_stats(), run);
  EXPECT_EQ(s.find('\n'), std::string::npos);
  EXPECT_NE(s.find("1000 boxes, 321 pairs, method mgcd, 2 threads"), std::string::npos) << s;
  EXPECT_NE(s.find("warm 0.02 s (20000.0 ns/object, median of 4)"), std::string::npos) << s;
  EXPECT_NE(s.find("cold 0.1 s"), std::string::npos) << s;
  run.warm.reset();
  EXPECT_NE(mgcd::io::detect_summary(example_stats(), run).find("cold 0.1 s (100000.0 ns/object)"),
            std::string::npos);
}
