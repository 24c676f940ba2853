// mgcd-detect end to end: every method gives the brute-force pair set, in both file formats,
// open and periodic; the stats document and the summary line hold what they promise.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app_test_util.hpp"
#include "mgcd/core/workloads.hpp"
#include "mgcd/io/domain_text.hpp"
#include "mgcd/io/files.hpp"

namespace {
namespace wl = mgcd::workloads;
using mgcd::test::IndexPairs;
using mgcd::test::kDetect;
using mgcd::test::run_program;

const std::vector<std::string> kMethods = {"mgcd", "mgcd-single-insert", "nbs", "boxing", "brute"};

struct Input {
  std::string name;
  wl::Workload w;
};

std::vector<Input> open_inputs() {
  return {
      {"monosize", wl::scatter(wl::monosize(2000, 1.0), 0.2, 11)},
      {"bimodal", wl::scatter(wl::bimodal(20, 10.0, 2000, 1.0), 0.1, 12)},
      {"uniform", wl::scatter(wl::uniform_sizes(2000, 1.0, 20.0, 13), 0.1, 14)},
      {"powerlaw", wl::scatter(wl::power_law(2000, 1.0, 50.0, 3.0, 15), 0.15, 16)},
      {"clustered", wl::clustered(wl::power_law(2000, 1.0, 10.0, 3.0, 17), 0.05, 4, 0.03, 18)},
  };
}

// Runs mgcd-detect and returns the pairs it wrote (checking the run succeeded).
IndexPairs detect(const mgcd::test::ScratchDir& dir, const std::string& boxes,
                  const std::string& pairs, std::vector<std::string> extra) {
  std::vector<std::string> args = {"--boxes", boxes, "--pairs", pairs, "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_program(kDetect, args, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  if (r.exit_code != 0) return {};
  IndexPairs got = mgcd::test::indices(mgcd::io::read_pairs(pairs));  // checks i < j, sorted
  std::filesystem::remove(pairs);
  return got;
}
}  // namespace

TEST(MgcdDetect, EveryMethodMatchesBruteForceInBothFormats) {
  mgcd::test::ScratchDir dir;
  for (const Input& in : open_inputs()) {
    const IndexPairs want = mgcd::test::oracle(in.w.boxes, mgcd::Domain::open());
    ASSERT_GT(want.size(), 50u) << in.name << ": the input should have contacts";
    for (const char* ext : {".csv", ".npy"}) {
      const std::string boxes = (dir / (in.name + ext)).string();
      mgcd::io::write_boxes(boxes, in.w.boxes, false);
      for (const std::string& m : kMethods) {
        const std::string pairs = (dir / (std::string("pairs") + ext)).string();
        EXPECT_EQ(detect(dir, boxes, pairs, {"--method", m}), want) << in.name << ext << " " << m;
      }
      for (const char* m : {"mgcd", "mgcd-single-insert", "nbs"}) {
        const std::string pairs = (dir / (std::string("pairs") + ext)).string();
        EXPECT_EQ(detect(dir, boxes, pairs, {"--method", m, "--storage", "hash"}), want)
            << in.name << ext << " " << m << " hash";
      }
    }
  }
}

TEST(MgcdDetect, LevelOptionsAndThreadsDoNotChangeThePairs) {
  mgcd::test::ScratchDir dir;
  const Input in = open_inputs()[3];  // power law: several levels
  const std::string boxes = (dir / "b.npy").string(), pairs = (dir / "p.csv").string();
  mgcd::io::write_boxes(boxes, in.w.boxes, false);
  const IndexPairs want = mgcd::test::oracle(in.w.boxes, mgcd::Domain::open());
  EXPECT_EQ(detect(dir, boxes, pairs, {"--level-ratio", "4", "--threads", "1"}), want);
  EXPECT_EQ(detect(dir, boxes, pairs, {"--levels", "20,5,2", "--threads", "2"}), want);
  EXPECT_EQ(detect(dir, boxes, pairs, {"--method", "mgcd-single-insert", "--levels", "8"}), want);
  // Box file as CSV, pairs as .npy: the formats are chosen independently.
  const std::string csv = (dir / "b.csv").string();
  mgcd::io::write_boxes(csv, in.w.boxes, false);
  EXPECT_EQ(detect(dir, csv, (dir / "p.npy").string(), {}), want);
}

TEST(MgcdDetect, PeriodicDomainsMatchBruteForce) {
  mgcd::test::ScratchDir dir;
  for (const std::string axes : {"xyz", "xy", "z"}) {
    const std::array<bool, 3> periodic = mgcd::io::parse_axes(axes);
    const wl::Workload w = wl::scatter(wl::uniform_sizes(1500, 1.0, 4.0, 21), 0.2, 22, periodic);
    const IndexPairs want = mgcd::test::oracle(w.boxes, w.domain);
    // Straddling pairs exist, so an open detection gives fewer pairs: the test can tell.
    ASSERT_LT(mgcd::test::oracle(w.boxes, mgcd::Domain::open()).size(), want.size()) << axes;
    for (const char* ext : {".csv", ".npy"}) {
      const std::string boxes = (dir / (std::string("b") + ext)).string();
      mgcd::io::write_boxes(boxes, w.boxes, true);
      const std::string domain = mgcd::io::domain_bounds_string(w.domain);
      for (const std::string& m : kMethods)
        EXPECT_EQ(detect(dir, boxes, (dir / (std::string("p") + ext)).string(),
                         {"--method", m, "--domain", domain, "--periodic", axes}),
                  want)
            << axes << ext << " " << m;
    }
  }
}

TEST(MgcdDetect, PipelineFromMgcdBoxesWithItsPrintedDomain) {
  mgcd::test::ScratchDir dir;
  const std::string boxes = (dir / "b.npy").string();
  const auto gen = run_program(mgcd::test::kBoxes,
                               {"--workload", "powerlaw", "--n", "3000", "--ratio", "5",
                                "--periodic", "xy", "--seed", "4", "--out", boxes, "--quiet"},
                               dir.path());
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  ASSERT_FALSE(gen.out.empty());
  const std::string domain = gen.out.substr(0, gen.out.find('\n'));
  mgcd::Domain d = mgcd::io::parse_domain_bounds(domain);
  d.periodic = {true, true, false};
  const IndexPairs want = mgcd::test::oracle(mgcd::io::read_boxes(boxes), d);
  ASSERT_FALSE(want.empty());
  EXPECT_EQ(detect(dir, boxes, (dir / "p.csv").string(), {"--domain", domain, "--periodic", "xy"}),
            want);
}

TEST(MgcdDetect, EmptyInputGivesEmptyOutputs) {
  mgcd::test::ScratchDir dir;
  mgcd::test::write_file(dir / "b.csv", "xmin,ymin,zmin,xmax,ymax,zmax\n");
  for (const std::string& m : kMethods) {
    const auto r = run_program(kDetect,
                               {"--boxes", (dir / "b.csv").string(), "--pairs",
                                (dir / "p.csv").string(), "--method", m, "--force", "--quiet"},
                               dir.path());
    EXPECT_EQ(r.exit_code, 0) << m << ": " << r.err;
    EXPECT_EQ(mgcd::test::read_file(dir / "p.csv"), "i,j\n") << m;
  }
  const auto r = run_program(kDetect,
                             {"--boxes", (dir / "b.csv").string(), "--pairs",
                              (dir / "p.npy").string(), "--stats", (dir / "s.json").string()},
                             dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(mgcd::io::read_pairs(dir / "p.npy").empty());
  const auto j = nlohmann::json::parse(mgcd::test::read_file(dir / "s.json"));
  EXPECT_EQ(j["n"], 0);
  EXPECT_EQ(j["pairs"], 0);
  EXPECT_TRUE(j["bytes_per_object"].is_null());
}

TEST(MgcdDetect, PairsFileIsSortedWithIBelowJ) {
  mgcd::test::ScratchDir dir;
  const Input in = open_inputs()[1];
  const std::string boxes = (dir / "b.csv").string(), pairs = (dir / "p.csv").string();
  mgcd::io::write_boxes(boxes, in.w.boxes, false);
  ASSERT_EQ(
      run_program(kDetect, {"--boxes", boxes, "--pairs", pairs, "--quiet"}, dir.path()).exit_code,
      0);
  const std::string text = mgcd::test::read_file(pairs);
  ASSERT_EQ(text.substr(0, 4), "i,j\n");
  std::istringstream rows(text.substr(4));
  long prev_i = -1, prev_j = -1, i = 0, j = 0, count = 0;
  char comma = 0;
  while (rows >> i >> comma >> j) {
    EXPECT_LT(i, j);
    EXPECT_TRUE(i > prev_i || (i == prev_i && j > prev_j)) << i << "," << j;
    prev_i = i;
    prev_j = j;
    ++count;
  }
  EXPECT_EQ(static_cast<std::size_t>(count),
            mgcd::test::oracle(in.w.boxes, mgcd::Domain::open()).size());
}

TEST(MgcdDetect, StatsJsonHasTheKeysAndAgreesWithThePairs) {
  mgcd::test::ScratchDir dir;
  const Input in = open_inputs()[3];
  const std::string boxes = (dir / "b.npy").string(), pairs = (dir / "p.npy").string();
  const std::string stats = (dir / "s.json").string();
  mgcd::io::write_boxes(boxes, in.w.boxes, false);
  const auto r = run_program(kDetect,
                             {"--boxes", boxes, "--pairs", pairs, "--stats", stats, "--threads",
                              "1", "--domain", "-100,-100,-100,500,500,500"},
                             dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(mgcd::test::read_file(stats));
  for (const char* key :
       {"version", "input", "output", "n", "pairs", "candidates", "method", "storage", "threads",
        "repeat", "domain", "levels", "seconds", "peak_bytes", "bytes_per_object"})
    EXPECT_TRUE(j.contains(key)) << key;
  const std::size_t n_pairs = mgcd::io::read_pairs(pairs).size();
  EXPECT_EQ(j["pairs"].get<std::size_t>(), n_pairs);
  EXPECT_EQ(j["n"].get<std::size_t>(), in.w.boxes.size());
  EXPECT_EQ(j["method"], "mgcd");
  EXPECT_EQ(j["storage"], "sorted");
  EXPECT_EQ(j["threads"], 1);
  EXPECT_EQ(j["version"], MGCD_VERSION);
  EXPECT_EQ(j["input"], boxes);
  EXPECT_EQ(j["domain"]["lo"][0], -100.0);
  EXPECT_EQ(j["domain"]["hi"][2], 500.0);
  EXPECT_EQ(j["domain"]["periodic"], nlohmann::json::parse("[false, false, false]"));
  EXPECT_GE(j["candidates"].get<std::size_t>(), n_pairs);
  EXPECT_GT(j["peak_bytes"].get<std::size_t>(), 0u);
  ASSERT_GE(j["levels"].size(), 2u);  // sizes 1..50 at ratio 2
  std::size_t level_pairs = 0, natives = 0;
  for (const auto& l : j["levels"]) {
    for (const char* key : {"cell_size", "cell_edge", "native", "target", "native_cells",
                            "target_cells", "entries", "pairs"})
      EXPECT_TRUE(l.contains(key)) << key;
    level_pairs += l["pairs"].get<std::size_t>();
    natives += l["native"].get<std::size_t>();
  }
  EXPECT_EQ(level_pairs, n_pairs);        // each pair is found on exactly one level
  EXPECT_EQ(natives, in.w.boxes.size());  // each box is native to exactly one level
  for (const char* phase : {"validate", "bin", "scan", "merge", "total"})
    EXPECT_GE(j["seconds"]["cold"][phase].get<double>(), 0.0) << phase;
  EXPECT_GT(j["seconds"]["cold"]["total"].get<double>(), 0.0);
  EXPECT_TRUE(j["seconds"]["warm"].is_null());
  EXPECT_EQ(j["repeat"], 1);
  // The summary line on stderr: n, pairs, method, threads, time.
  EXPECT_NE(r.err.find("mgcd-detect: 2000 boxes, " + std::to_string(n_pairs) +
                       " pairs, method mgcd, 1 thread: cold "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("ns/object"), std::string::npos) << r.err;
}

TEST(MgcdDetect, RepeatReportsWarmTimes) {
  mgcd::test::ScratchDir dir;
  const std::string boxes = (dir / "b.npy").string(), stats = (dir / "s.json").string();
  mgcd::io::write_boxes(boxes, open_inputs()[0].w.boxes, false);
  const auto r = run_program(kDetect,
                             {"--boxes", boxes, "--pairs", (dir / "p.npy").string(), "--stats",
                              stats, "--repeat", "3", "--method", "nbs", "--storage", "hash"},
                             dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(mgcd::test::read_file(stats));
  EXPECT_EQ(j["repeat"], 3);
  EXPECT_EQ(j["method"], "nbs");
  EXPECT_EQ(j["storage"], "hash");
  ASSERT_TRUE(j["seconds"]["warm"].is_object());
  for (const char* phase : {"validate", "bin", "scan", "merge", "total"}) {
    EXPECT_GE(j["seconds"]["warm"][phase].get<double>(), 0.0) << phase;
    EXPECT_GE(j["seconds"]["cold"][phase].get<double>(), 0.0) << phase;
  }
  EXPECT_GT(j["seconds"]["warm"]["total"].get<double>(), 0.0);
  EXPECT_NE(r.err.find("median of 2"), std::string::npos) << r.err;
}

TEST(MgcdDetect, ThreadsComeFromTheOptionElseTheEnvironment) {
  mgcd::test::ScratchDir dir;
  const std::string boxes = (dir / "b.npy").string(), stats = (dir / "s.json").string();
  mgcd::io::write_boxes(boxes, open_inputs()[0].w.boxes, false);
  auto threads = [&](std::vector<std::string> extra, const std::string& env) {
    std::vector<std::string> args = {"--boxes", boxes, "--pairs", (dir / "p.npy").string(),
                                     "--stats", stats, "--force", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_program(kDetect, args, dir.path(), {{"MGCD_THREADS", env}});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(mgcd::test::read_file(stats))["threads"].get<int>();
  };
  EXPECT_EQ(threads({}, "1"), 1);
  EXPECT_EQ(threads({"--threads", "1"}, "2"), 1);
  EXPECT_GE(threads({}, ""), 1);
}

TEST(MgcdDetect, QuietSuppressesTheSummaryAndHelpExitsZero) {
  mgcd::test::ScratchDir dir;
  const std::string boxes = (dir / "b.csv").string();
  mgcd::io::write_boxes(boxes, open_inputs()[0].w.boxes, false);
  const auto loud =
      run_program(kDetect, {"--boxes", boxes, "--pairs", (dir / "p.csv").string()}, dir.path());
  EXPECT_EQ(loud.exit_code, 0);
  EXPECT_EQ(std::count(loud.err.begin(), loud.err.end(), '\n'), 1) << loud.err;
  const auto help = run_program(kDetect, {"--help"}, dir.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--boxes"), std::string::npos);
  EXPECT_NE(help.out.find("--repeat"), std::string::npos);
  const auto version = run_program(kDetect, {"--version"}, dir.path());
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find(MGCD_VERSION), std::string::npos);
}
