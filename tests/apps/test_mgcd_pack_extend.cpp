// mgcd-pack: extending a finished run (resumed with more steps or another settled criterion),
// --until, what may and may not change on a resume, and --tune-threads on a resumed state.
#include <gtest/gtest.h>

#include <string>

#include "mgcd/io/checkpoint.hpp"
#include "test_mgcd_pack_util.hpp"

namespace {

using mgcd::test::kPack;
using mgcd::test::ScratchDir;
namespace fs = std::filesystem;

// The tiny scenario with another [run] total (and optionally more keys of [run]).
std::string tiny_with_total(const std::string& total, const std::string& extra = "") {
  std::string s = mgcd::test::tiny_scenario(extra);
  const std::string from = "total_steps = 6000\n";
  s.replace(s.find(from), from.size(), "total_steps = " + total + "\n");
  return s;
}

mgcd::test::ProgramResult pack(const ScratchDir& dir, const std::vector<std::string>& args) {
  return mgcd::test::run_program(kPack, args, dir.path());
}

TEST(MgcdPackExtend, AFinishedRunGoesOnBitwiseAsIfItHadBeenLonger) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "short.toml", mgcd::test::tiny_scenario());
  mgcd::test::write_file(dir / "long.toml", tiny_with_total("7500"));
  const fs::path a = dir / "a", b = dir / "b";
  auto r = pack(dir, {(dir / "short.toml").string(), "--out", a.string(), "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json first = mgcd::test::read_json(a / "summary.json");
  ASSERT_EQ(first["steps"], 6000);
  EXPECT_EQ(first["run_wall_seconds"], first["wall_seconds"]);
  r = pack(dir, {(dir / "long.toml").string(), "--out", b.string(), "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Extend the finished run in its own folder, at another thread count.
  r = pack(dir, {(dir / "long.toml").string(), "--resume", (a / "checkpoint.bin").string(), "--out",
                 a.string(), "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json ext = mgcd::test::read_json(a / "summary.json");
  const nlohmann::json whole = mgcd::test::read_json(b / "summary.json");
  EXPECT_EQ(ext["resumed_from_step"], 6000);
  EXPECT_EQ(ext["steps"], 7500);
  EXPECT_EQ(ext["state_hash"], whole["state_hash"]);
  EXPECT_EQ(ext["scenario_hash"], whole["scenario_hash"]);
  // The run's wall time adds the process it continued.
  EXPECT_DOUBLE_EQ(ext["run_wall_seconds"].get<double>(),
                   first["wall_seconds"].get<double>() + ext["wall_seconds"].get<double>());
  EXPECT_EQ(mgcd::test::read_csv_rows(a / "history.csv"),
            mgcd::test::read_csv_rows(b / "history.csv"));
  mgcd::test::expect_complete_series(a);
}

// --until: a batch job's share of a run. It stops at that step with a checkpoint and exit 0; the
// resumed run ends bitwise as the uninterrupted one, with the same frames and history; a step
// not after the start is refused before anything is written.
TEST(MgcdPackExtend, UntilStopsWithACheckpointAndTheResumeIsOneRun) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "s.toml", mgcd::test::tiny_scenario());
  const fs::path a = dir / "a", b = dir / "b";
  auto r = pack(dir, {(dir / "s.toml").string(), "--out", a.string(), "--until", "2500"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE((r.out + r.err).find("stopped at step 2500 (--until)"), std::string::npos) << r.err;
  const nlohmann::json part = mgcd::test::read_json(a / "summary.json");
  EXPECT_EQ(part["end"], "until");
  EXPECT_EQ(part["steps"], 2500);
  EXPECT_EQ(mgcd::io::load_checkpoint(a / "checkpoint.bin").state.step, 2500u);
  r = pack(dir, {(dir / "s.toml").string(), "--resume", (a / "checkpoint.bin").string(), "--out",
                 a.string(), "--until", "2500"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--until 2500 is not after the start, step 2500"), std::string::npos)
      << r.err;
  r = pack(dir, {(dir / "s.toml").string(), "--resume", (a / "checkpoint.bin").string(), "--out",
                 a.string(), "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = pack(dir, {(dir / "s.toml").string(), "--out", b.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json resumed = mgcd::test::read_json(a / "summary.json");
  const nlohmann::json whole = mgcd::test::read_json(b / "summary.json");
  EXPECT_EQ(resumed["end"], whole["end"]);
  EXPECT_EQ(resumed["steps"], whole["steps"]);
  EXPECT_EQ(resumed["state_hash"], whole["state_hash"]);
  EXPECT_EQ(mgcd::test::read_csv_rows(a / "history.csv"),
            mgcd::test::read_csv_rows(b / "history.csv"));
  EXPECT_EQ(mgcd::test::read_file(a / "series.pvd"), mgcd::test::read_file(b / "series.pvd"));
  mgcd::test::expect_complete_series(a);
}

TEST(MgcdPackExtend, ASettledCriterionMayChangeOnResume) {
  ScratchDir dir;
  mgcd::test::write_file(
      dir / "quiet.toml",
      tiny_with_total("6000", "settled_ke_per_particle = 1e3\nsettle_min_steps = 10\n"));
  mgcd::test::write_file(dir / "on.toml", tiny_with_total("6000"));
  const fs::path a = dir / "a";
  auto r = pack(dir, {(dir / "quiet.toml").string(), "--out", a.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json settled = mgcd::test::read_json(a / "summary.json");
  ASSERT_EQ(settled["end"], "settled");
  ASSERT_LT(settled["steps"].get<int>(), 6000);
  // The same bed, criterion off: it goes on to total_steps.
  r = pack(dir, {(dir / "on.toml").string(), "--resume", (a / "checkpoint.bin").string(), "--out",
                 a.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json on = mgcd::test::read_json(a / "summary.json");
  EXPECT_EQ(on["end"], "step limit");
  EXPECT_EQ(on["steps"], 6000);
  EXPECT_EQ(on["resumed_from_step"], settled["steps"]);
}

TEST(MgcdPackExtend, AChangedStepKeyIsStillRefused) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "short.toml", mgcd::test::tiny_scenario());
  const fs::path a = dir / "a";
  ASSERT_EQ(pack(dir, {(dir / "short.toml").string(), "--out", a.string()}).exit_code, 0);
  for (const std::string& changed : {std::string("dt = 2e-5\n"), std::string("skin = 0.004\n"),
                                     std::string("gravity = 5.0\n")}) {
    mgcd::test::write_file(dir / "other.toml", tiny_with_total("8000", changed));
    const auto r = pack(dir, {(dir / "other.toml").string(), "--resume",
                              (a / "checkpoint.bin").string(), "--out", (dir / "x").string()});
    mgcd::test::expect_pack_failure(r, "belongs to another scenario");
    EXPECT_NE(r.err.find("run.total_steps"), std::string::npos) << r.err;  // says what may change
    EXPECT_FALSE(fs::exists(dir / "x")) << changed;
  }
}

TEST(MgcdPackExtend, TuneThreadsTimesTheResumedState) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "short.toml", mgcd::test::tiny_scenario());
  mgcd::test::write_file(dir / "long.toml", tiny_with_total("9000"));
  const fs::path a = dir / "a";
  ASSERT_EQ(pack(dir, {(dir / "short.toml").string(), "--out", a.string()}).exit_code, 0);
  const auto r = pack(dir, {(dir / "long.toml").string(), "--tune-threads", "--threads", "2",
                            "--resume", (a / "checkpoint.bin").string(), "--tune-steps", "60"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("60 timed steps per thread count"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("from step 6000 of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n      2 "), std::string::npos) << r.out;
  // The stage profile and the projections.
  EXPECT_NE(r.out.find("serial: "), std::string::npos) << r.out;
  for (const char* p : {"\n      8 ", "\n     16 ", "\n     64 "})
    EXPECT_NE(r.out.find(p), std::string::npos) << p << r.out;
  // --tune-steps alone is a usage error.
  mgcd::test::expect_pack_failure(pack(dir, {(dir / "long.toml").string(), "--tune-steps", "5"}),
                                  "--tune-steps is an option of --tune-threads");
}

}  // namespace
