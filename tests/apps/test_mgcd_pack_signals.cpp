// Stopping and resuming mgcd-pack: SIGTERM / SIGINT mid-run (exit 143 / 130, a loadable
// checkpoint, a series of complete frames), SIGKILL (the last checkpoint and a valid series
// stay), and --resume from either reaching the bitwise state of an uninterrupted run, also
// with another thread count.
#include <gtest/gtest.h>

#include "mgcd/io/checkpoint.hpp"
#include "test_mgcd_pack_util.hpp"

namespace {

using mgcd::test::Background;
using mgcd::test::kPack;
using mgcd::test::ScratchDir;
namespace fs = std::filesystem;

class MgcdPackStop : public ::testing::Test {
 protected:
  void SetUp() override {
    mgcd::test::write_file(dir_ / "s.toml", mgcd::test::signal_scenario());
    // The reference: the same scenario, never stopped, at 2 threads.
    const auto r = mgcd::test::run_program(
        kPack, {scenario(), "--out", (dir_ / "ref").string(), "--threads", "2", "--quiet"},
        dir_.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    reference_ = mgcd::test::read_json(dir_ / "ref" / "summary.json");
    ASSERT_EQ(reference_["steps"], 15000);
  }
  [[nodiscard]] std::string scenario() const { return (dir_ / "s.toml").string(); }

  // Starts a run into `out`, waits until its series lists `frames` frames, sends `sig`.
  int stop_after_frames(const fs::path& out, std::size_t frames, int sig) {
    Background bg(kPack, {scenario(), "--out", out.string(), "--threads", "2", "--quiet"},
                  dir_.path());
    const bool ready = bg.wait_until([&] { return mgcd::test::listed_frames(out) >= frames; });
    EXPECT_TRUE(ready && bg.running()) << "the run ended before the signal: " << bg.err();
    bg.signal(sig);
    const int status = bg.wait();
    err_ = bg.err();
    return status;
  }

  // Resumes from `checkpoint` into `out` and checks the final state against the reference.
  void expect_resume_matches(const fs::path& checkpoint, const fs::path& out, int threads) {
    const auto r = mgcd::test::run_program(
        kPack, {scenario(), "--out", out.string(), "--resume", checkpoint.string(), "--threads",
                std::to_string(threads), "--quiet"},
        dir_.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json s = mgcd::test::read_json(out / "summary.json");
    EXPECT_EQ(s["steps"], 15000);
    EXPECT_EQ(s["threads"], threads);
    EXPECT_FALSE(s["resumed_from_step"].is_null());
    EXPECT_EQ(s["state_hash"], reference_["state_hash"]);
    EXPECT_EQ(s["packing_density"], reference_["packing_density"]);
    EXPECT_EQ(s["scenario_hash"], reference_["scenario_hash"]);
  }

  // The series in `out` lists the reference's frames (times and files), each complete.
  void expect_series_matches_reference(const fs::path& out) const {
    const auto ref_frames = mgcd::io::read_pvd(dir_ / "ref" / "series.pvd");
    const auto all = mgcd::io::read_pvd(out / "series.pvd");
    ASSERT_EQ(all.size(), ref_frames.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
      EXPECT_EQ(all[k].time, ref_frames[k].time) << k;
      EXPECT_EQ(all[k].file, ref_frames[k].file) << k;
    }
    mgcd::test::expect_complete_series(out);
  }

  ScratchDir dir_;
  nlohmann::json reference_;
  std::string err_;
};

TEST_F(MgcdPackStop, SigtermCheckpointsThenResumeMatchesAtOneThread) {
  const fs::path out = dir_ / "run";
  const int status = stop_after_frames(out, 3, SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(status), 143) << err_;
  EXPECT_NE(err_.find("stopped by SIGTERM at step"), std::string::npos) << err_;

  const nlohmann::json s = mgcd::test::read_json(out / "summary.json");
  EXPECT_EQ(s["end"], "interrupted");
  EXPECT_EQ(s["exit_code"], 143);
  const auto ck = mgcd::io::load_checkpoint(out / "checkpoint.bin");
  EXPECT_EQ(ck.state.step, s["steps"].get<std::uint64_t>());
  EXPECT_GT(ck.state.step, 0u);
  EXPECT_LT(ck.state.step, 15000u);
  mgcd::test::expect_complete_series(out);
  // Frames are those of multiples of 500 up to the stop, no more.
  const auto frames = mgcd::io::read_pvd(out / "series.pvd");
  EXPECT_EQ(frames.size(), ck.state.step / 500 + 1);

  // Into a fresh folder at 1 thread: a series from the checkpoint's step on.
  expect_resume_matches(out / "checkpoint.bin", dir_ / "elsewhere", 1);
  const auto fresh = mgcd::io::read_pvd(dir_ / "elsewhere" / "series.pvd");
  ASSERT_FALSE(fresh.empty());
  EXPECT_NEAR(fresh.front().time, static_cast<double>(ck.state.step) * 1e-5, 1e-12);
  EXPECT_NEAR(fresh.back().time, 0.15, 1e-12);
  // In the run's own folder: the series and the history are continued, and equal the
  // reference's.
  expect_resume_matches(out / "checkpoint.bin", out, 1);
  EXPECT_EQ(mgcd::test::read_file(out / "history.csv"),
            mgcd::test::read_file(dir_ / "ref" / "history.csv"));
  expect_series_matches_reference(out);
}

TEST_F(MgcdPackStop, SigintExits130) {
  const int status = stop_after_frames(dir_ / "run", 2, SIGINT);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << err_;
  EXPECT_EQ(mgcd::test::read_json(dir_ / "run" / "summary.json")["end"], "interrupted");
  (void)mgcd::io::load_checkpoint(dir_ / "run" / "checkpoint.bin");
}

TEST_F(MgcdPackStop, SigkillLeavesTheLastCheckpointAndAValidSeries) {
  const fs::path out = dir_ / "run";
  // Past the second checkpoint (steps 1000, 2000) with frames still being written.
  const int status = stop_after_frames(out, 6, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const auto ck = mgcd::io::load_checkpoint(out / "checkpoint.bin");
  EXPECT_EQ(ck.state.step % 1000, 0u);
  EXPECT_GE(ck.state.step, 2000u);
  EXPECT_GE(mgcd::test::listed_frames(out), 6u);
  mgcd::test::expect_complete_series(out);
  // Resuming from it, in its own folder, at 1 thread, ends where the reference did, and its
  // history keeps the rows up to the checkpoint, drops the later ones and goes on: the file
  // equals the uninterrupted run's.
  expect_resume_matches(out / "checkpoint.bin", out, 1);
  mgcd::test::expect_complete_series(out);
  EXPECT_EQ(mgcd::test::read_file(out / "history.csv"),
            mgcd::test::read_file(dir_ / "ref" / "history.csv"));
}

}  // namespace

namespace {

// A kill after the checkpoint of a frame step was saved and before that frame was listed (the
// frame is written in the background; the checkpoint right after it is handed over) left the
// series without the checkpoint's frame for good: the resumed run continued from the next
// frame step, numbering its frames one lower. Found by the kill-and-resume soak
// (tests/apps/soak_kill_resume.py: 149 frames listed instead of 161 after 20 kills). The
// resumed run now writes the checkpoint's frame when the series lacks it.
TEST_F(MgcdPackStop, ResumeWritesTheCheckpointsFrameWhenAKillLostIt) {
  const fs::path out = dir_ / "run";
  const int status = stop_after_frames(out, 6, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto ck = mgcd::io::load_checkpoint(out / "checkpoint.bin");
  ASSERT_EQ(ck.state.step % 500, 0u);
  // The state a kill between the checkpoint and the frame's listing leaves.
  std::vector<mgcd::io::SeriesEntry> listed = mgcd::io::read_pvd(out / "series.pvd");
  const double t = static_cast<double>(ck.state.step) * 1e-5;
  std::erase_if(listed, [&](const mgcd::io::SeriesEntry& e) { return e.time >= t - 1e-12; });
  mgcd::io::write_pvd(out / "series.pvd", listed);

  expect_resume_matches(out / "checkpoint.bin", out, 2);
  expect_series_matches_reference(out);
}

}  // namespace
