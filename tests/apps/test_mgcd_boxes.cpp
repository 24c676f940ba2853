// mgcd-boxes end to end: seeded, reproducible inputs in both formats, the domain line on
// stdout, and the same error conventions as mgcd-detect.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "app_test_util.hpp"
#include "mgcd/core/geometry.hpp"
#include "mgcd/io/domain_text.hpp"
#include "mgcd/io/files.hpp"

namespace {
using mgcd::test::kBoxes;
using mgcd::test::run_program;
using Names = std::vector<std::string>;

mgcd::test::ProgramResult boxes(const mgcd::test::ScratchDir& dir, std::vector<std::string> args) {
  return run_program(kBoxes, args, dir.path());
}
}  // namespace

TEST(MgcdBoxes, EveryWorkloadInBothFormats) {
  mgcd::test::ScratchDir dir;
  for (const char* workload : {"monosize", "bimodal", "uniform", "powerlaw", "clustered"}) {
    for (const char* ext : {".csv", ".npy"}) {
      const std::string out = (dir / (std::string(workload) + ext)).string();
      const auto r = boxes(
          dir, {"--workload", workload, "--n", "1000", "--ratio", "8", "--out", out, "--quiet"});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_EQ(r.err, "");
      const mgcd::Domain d = mgcd::io::parse_domain_bounds(r.out.substr(0, r.out.find('\n')));
      const std::vector<mgcd::Aabb> b = mgcd::io::read_boxes(out);
      ASSERT_EQ(b.size(), 1000u) << workload;
      double smin = 1e300, smax = 0, volume = 0;
      for (const mgcd::Aabb& a : b) {
        const double s = mgcd::longest_side(a);
        smin = std::min(smin, s);
        smax = std::max(smax, s);
        volume += s * s * s;
      }
      const double L = d.hi[0] - d.lo[0];
      EXPECT_NEAR(volume / (L * L * L), 0.1, 1e-9) << workload;  // --density default
      EXPECT_GE(smin, 1.0 - 1e-12) << workload;
      EXPECT_LE(smax, 8.0 + 1e-12) << workload;
      if (std::string(workload) == "monosize") {
        EXPECT_NEAR(smax, 1.0, 1e-12);
      }
      if (std::string(workload) == "bimodal") {
        EXPECT_NEAR(smax, 8.0, 1e-12);
      }
    }
  }
}

TEST(MgcdBoxes, SameSeedSameFileOtherSeedOtherFile) {
  mgcd::test::ScratchDir dir;
  auto make = [&](const std::string& name, const std::string& seed) {
    const auto r =
        boxes(dir, {"--workload", "powerlaw", "--n", "500", "--seed", seed, "--out",
                    (dir / name).string(), "--domain-out", (dir / (name + ".txt")).string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("mgcd-boxes: wrote 500 powerlaw boxes"), std::string::npos) << r.err;
    EXPECT_EQ(mgcd::test::read_file(dir / (name + ".txt")), r.out);  // --domain-out = stdout
    return mgcd::test::read_file(dir / name);
  };
  const std::string a = make("a.npy", "7"), b = make("b.npy", "7"), c = make("c.npy", "8");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(MgcdBoxes, PeriodicWorkloadPassesValidation) {
  mgcd::test::ScratchDir dir;
  const std::string out = (dir / "b.npy").string();
  const auto r = boxes(dir, {"--workload", "uniform", "--n", "2000", "--ratio", "3", "--periodic",
                             "xyz", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  mgcd::Domain d = mgcd::io::parse_domain_bounds(r.out.substr(0, r.out.find('\n')));
  d.periodic = {true, true, true};
  auto brute = mgcd::make_detector(mgcd::Method::kBruteForce);
  mgcd::PairList pairs;
  EXPECT_TRUE(brute->detect(mgcd::io::read_boxes(out), d, pairs).ok());
}

TEST(MgcdBoxes, ErrorsAreOneLineAndLeaveNoFile) {
  mgcd::test::ScratchDir dir;
  const std::string out = (dir / "b.csv").string();
  struct Case {
    std::vector<std::string> args;
    const char* says;
  } cases[] = {
      {{"--workload", "gaussian", "--n", "10", "--out", out}, "--workload 'gaussian' is unknown"},
      {{"--workload", "monosize", "--n", "0", "--out", out}, "--n must be at least 1"},
      {{"--workload", "monosize", "--n", "10", "--out", (dir / "b.txt").string()},
       "unknown file type '.txt'"},
      {{"--workload", "uniform", "--n", "10", "--ratio", "0.5", "--out", out}, "--ratio"},
      {{"--workload", "uniform", "--n", "10", "--density", "-1", "--out", out}, "--density"},
      {{"--workload", "powerlaw", "--n", "10", "--exponent", "1", "--out", out}, "--exponent"},
      {{"--workload", "bimodal", "--n", "10", "--n-big", "11", "--out", out}, "--n-big 11"},
      // One cube at density 0.5 sits in a cube of side 1.26 s: longer than half the period.
      {{"--workload", "monosize", "--n", "1", "--density", "0.5", "--periodic", "xy", "--out", out},
       "do not fit the periodic domain"},
      {{"--workload", "monosize", "--n", "10", "--periodic", "xyw", "--out", out}, "'w'"},
      {{"--workload", "monosize", "--out", out}, "--n is required"},
      {{"--workload", "monosize", "--n", "ten", "--out", out}, "--n"},
  };
  for (const Case& c : cases) {
    const auto r = boxes(dir, c.args);
    mgcd::test::expect_clean_failure(r, "mgcd-boxes", c.says);
    EXPECT_TRUE(dir.entries().empty()) << c.says;
  }
  mgcd::test::write_file(out, "keep");
  const auto r = boxes(dir, {"--workload", "monosize", "--n", "10", "--out", out});
  mgcd::test::expect_clean_failure(r, "mgcd-boxes", "already exists; pass --force");
  EXPECT_EQ(mgcd::test::read_file(out), "keep");
  EXPECT_EQ(boxes(dir, {"--workload", "monosize", "--n", "10", "--out", out, "--force"}).exit_code,
            0);
  EXPECT_EQ(mgcd::io::read_boxes(out).size(), 10u);
  EXPECT_EQ(dir.entries(), Names{"b.csv"});
}
