// mgcd-detect's failures: each is exactly one line "mgcd-detect: error: ...", exit code 2, and
// leaves no OUT, no stats file and no temporary file behind.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app_test_util.hpp"
#include "mgcd/core/workloads.hpp"
#include "mgcd/io/files.hpp"

namespace {
using mgcd::test::kDetect;
using mgcd::test::run_program;
using Names = std::vector<std::string>;

class MgcdDetectErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto w = mgcd::workloads::scatter(mgcd::workloads::monosize(300, 1.0), 0.2, 5);
    boxes_ = w.boxes;
    mgcd::io::write_boxes(dir_ / "b.csv", boxes_, false);
    mgcd::io::write_boxes(dir_ / "b.npy", boxes_, false);
  }

  // Runs with --pairs OUT --stats STATS added and checks the failure left neither behind.
  void expect_failure(std::vector<std::string> args, const std::string& says,
                      Names inputs = {"b.csv", "b.npy"}) {
    args.insert(args.end(), {"--pairs", out(), "--stats", (dir_ / "s.json").string()});
    const auto r = run_program(kDetect, args, dir_.path());
    mgcd::test::expect_clean_failure(r, "mgcd-detect", says);
    EXPECT_EQ(dir_.entries(), inputs) << "after: " << r.err;
  }
  std::string in(const char* name = "b.csv") const { return (dir_ / name).string(); }
  std::string out() const { return (dir_ / "p.csv").string(); }

  mgcd::test::ScratchDir dir_;
  std::vector<mgcd::Aabb> boxes_;
};
}  // namespace

TEST_F(MgcdDetectErrors, MissingInputFile) {
  expect_failure({"--boxes", in("nope.csv")},
                 mgcd::test::cat({"cannot open '", in("nope.csv"), "'"}));
}

TEST_F(MgcdDetectErrors, MalformedRowNamesItsLine) {
  std::string text = mgcd::test::read_file(dir_ / "b.csv");
  // Break the 5th data row (line 6): a field that is not a number.
  std::size_t pos = 0;
  for (int k = 0; k < 5; ++k) pos = text.find('\n', pos) + 1;
  const std::size_t at = text.find(',', pos) + 1;
  text = mgcd::test::cat(
      {std::string_view(text).substr(0, at), "x", std::string_view(text).substr(at)});
  mgcd::test::write_file(dir_ / "bad.csv", text);
  expect_failure({"--boxes", in("bad.csv")},
                 mgcd::test::cat({"'", in("bad.csv"), "' line 6: field 'ymin'"}),
                 {"b.csv", "b.npy", "bad.csv"});
  // A short row.
  mgcd::test::write_file(dir_ / "bad.csv", "xmin,ymin,zmin,xmax,ymax,zmax\n0,0,0,1,1,1\n0,0,0\n");
  expect_failure({"--boxes", in("bad.csv")}, "line 3: expected 6 fields, found 3",
                 {"b.csv", "b.npy", "bad.csv"});
}

TEST_F(MgcdDetectErrors, WrongNpyDtype) {
  std::string bytes = mgcd::test::read_file(dir_ / "b.npy");
  bytes.replace(bytes.find("<f8"), 3, "<f4");
  mgcd::test::write_file(dir_ / "f4.npy", bytes);
  expect_failure({"--boxes", in("f4.npy")}, "found dtype '<f4', shape (300, 6)",
                 {"b.csv", "b.npy", "f4.npy"});
}

TEST_F(MgcdDetectErrors, BadOptionValues) {
  expect_failure({"--boxes", in(), "--method", "octree"}, "--method 'octree' is unknown");
  expect_failure({"--boxes", in(), "--storage", "tree"}, "--storage 'tree' is unknown");
  expect_failure({"--boxes", in(), "--threads", "0"}, "--threads must be a positive integer");
  expect_failure({"--boxes", in(), "--threads", "two"}, "--threads");
  expect_failure({"--boxes", in(), "--repeat", "0"}, "--repeat must be a positive integer");
  expect_failure({"--boxes", in(), "--level-ratio", "1"}, "--level-ratio");
  expect_failure({"--boxes", in(), "--levels", "2,5"}, "--levels");
  expect_failure({"--boxes", in(), "--levels", "2,x"}, "--levels '2,x': 'x' is not a number");
  expect_failure({"--boxes", in(), "--no-such-option"}, "no-such-option");
  expect_failure({"--boxes", in("b.txt")}, "unknown file type '.txt'");
  const auto r =
      run_program(kDetect, {"--boxes", in(), "--pairs", (dir_ / "p.txt").string()}, dir_.path());
  mgcd::test::expect_clean_failure(r, "mgcd-detect", "unknown file type '.txt'");
  const auto missing = run_program(kDetect, {"--pairs", out()}, dir_.path());
  mgcd::test::expect_clean_failure(missing, "mgcd-detect", "--boxes is required");
  EXPECT_EQ(dir_.entries(), (Names{"b.csv", "b.npy"}));
}

TEST_F(MgcdDetectErrors, ThreadsFromABadEnvironmentVariable) {
  const auto r = run_program(kDetect, {"--boxes", in(), "--pairs", out()}, dir_.path(),
                             {{"MGCD_THREADS", "many"}});
  mgcd::test::expect_clean_failure(r, "mgcd-detect", "MGCD_THREADS='many'");
  EXPECT_EQ(dir_.entries(), (Names{"b.csv", "b.npy"}));
}

TEST_F(MgcdDetectErrors, PeriodicNeedsADomain) {
  expect_failure({"--boxes", in(), "--periodic", "xy"}, "--periodic needs --domain");
  expect_failure({"--boxes", in(), "--domain", "0,0,0,100,100,100", "--periodic", "xq"},
                 "'q' is not one of x, y, z");
}

TEST_F(MgcdDetectErrors, BadDomainString) {
  expect_failure({"--boxes", in(), "--domain", "0,0,0,1,1"}, "six comma-separated numbers");
  expect_failure({"--boxes", in(), "--domain", "0,0,0,1,one,1"}, "ymax 'one' is not a finite");
  expect_failure({"--boxes", in(), "--domain", "0,0,5,1,1,1"}, "zmin > zmax");
  expect_failure({"--boxes", in(), "--domain", "0,0,0,0,1,1", "--periodic", "x"},
                 "periodic axis x needs min < max");
}

TEST_F(MgcdDetectErrors, NanBoxIsNamedByIndex) {
  std::vector<mgcd::Aabb> b = boxes_;
  b[123].hi[1] = std::numeric_limits<double>::quiet_NaN();
  mgcd::io::write_boxes(dir_ / "nan.npy", b, false);
  mgcd::io::write_boxes(dir_ / "nan.csv", b, false);
  for (const char* method : {"mgcd", "nbs", "brute"}) {
    expect_failure({"--boxes", in("nan.npy"), "--method", method}, "box 123",
                   {"b.csv", "b.npy", "nan.csv", "nan.npy"});
    expect_failure({"--boxes", in("nan.csv"), "--method", method}, "box 123",
                   {"b.csv", "b.npy", "nan.csv", "nan.npy"});
  }
}

TEST_F(MgcdDetectErrors, BoxTooLargeForThePeriod) {
  expect_failure({"--boxes", in(), "--domain", "0,0,0,1.5,100,100", "--periodic", "x"},
                 "half the period");
}

TEST_F(MgcdDetectErrors, ExistingOutputIsKeptWithoutForce) {
  mgcd::test::write_file(out(), "precious");
  expect_failure({"--boxes", in()},
                 mgcd::test::cat({"'", out(), "' (--pairs) already exists; pass --force"}),
                 {"b.csv", "b.npy", "p.csv"});
  EXPECT_EQ(mgcd::test::read_file(out()), "precious");
  mgcd::test::write_file(dir_ / "s.json", "{}");
  std::filesystem::remove(out());
  expect_failure({"--boxes", in()}, "(--stats) already exists", {"b.csv", "b.npy", "s.json"});
  EXPECT_EQ(mgcd::test::read_file(dir_ / "s.json"), "{}");
  // With --force both are replaced.
  mgcd::test::write_file(out(), "precious");
  const auto r = run_program(kDetect,
                             {"--boxes", in(), "--pairs", out(), "--stats",
                              (dir_ / "s.json").string(), "--force", "--quiet"},
                             dir_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(mgcd::test::read_file(out()).substr(0, 4), "i,j\n");
  EXPECT_NE(mgcd::test::read_file(dir_ / "s.json").find("\"pairs\""), std::string::npos);
  EXPECT_EQ(dir_.entries(), (Names{"b.csv", "b.npy", "p.csv", "s.json"}));
}

TEST_F(MgcdDetectErrors, OutputMayNotBeTheInput) {
  const auto r = run_program(kDetect, {"--boxes", in(), "--pairs", in(), "--force"}, dir_.path());
  mgcd::test::expect_clean_failure(r, "mgcd-detect", "--pairs names the input file");
  EXPECT_EQ(mgcd::io::read_boxes(in()).size(), boxes_.size());
}

TEST_F(MgcdDetectErrors, FailedRunWithForceLeavesTheOldOutputAlone) {
  mgcd::test::write_file(out(), "old");
  mgcd::test::write_file(dir_ / "bad.csv", "xmin,ymin,zmin,xmax,ymax,zmax\n0,0,0,1,1\n");
  const auto r =
      run_program(kDetect, {"--boxes", in("bad.csv"), "--pairs", out(), "--force"}, dir_.path());
  mgcd::test::expect_clean_failure(r, "mgcd-detect", "line 2");
  EXPECT_EQ(mgcd::test::read_file(out()), "old");
  EXPECT_EQ(dir_.entries(), (Names{"b.csv", "b.npy", "bad.csv", "p.csv"}));
}
