// mgcd-pack's error cases: each is one line "mgcd-pack: error: ...", exit code 2, and nothing
// written (no output folder created, a non-empty one left as it was).
#include <gtest/gtest.h>

#include "test_mgcd_pack_util.hpp"

namespace {

using mgcd::test::kPack;
using mgcd::test::ScratchDir;
namespace fs = std::filesystem;

// Runs the scenario `text` (written to dir/s.toml) into dir/out.
mgcd::test::ProgramResult run_text(const ScratchDir& dir, const std::string& text,
                                   std::vector<std::string> extra = {}) {
  mgcd::test::write_file(dir / "s.toml", text);
  std::vector<std::string> args = {(dir / "s.toml").string(), "--out", (dir / "out").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return mgcd::test::run_program(kPack, args, dir.path());
}

TEST(MgcdPackErrors, UnknownKeyNamesFileKeyAndLineAndWritesNothing) {
  ScratchDir dir;
  const auto r = run_text(dir, mgcd::test::tiny_scenario() + "[material]\nk_n = 1e7\nfriction = 0.3\n");
  mgcd::test::expect_pack_failure(r, "material.friction: unknown key");
  EXPECT_NE(r.err.find("s.toml' line 16"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(MgcdPackErrors, WrongTypeAndOutOfRange) {
  ScratchDir dir;
  mgcd::test::expect_pack_failure(run_text(dir, mgcd::test::tiny_scenario("dt = \"small\"\n")),
                                  "run.dt: expected a number (s), found a string");
  mgcd::test::expect_pack_failure(run_text(dir, mgcd::test::tiny_scenario("skin = -0.001\n")),
                                  "run.skin = -0.001: must be > 0 (m)");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(MgcdPackErrors, MissingScenarioFile) {
  ScratchDir dir;
  const auto r = mgcd::test::run_program(kPack, {(dir / "none.toml").string(), "--out",
                                                 (dir / "out").string()},
                                         dir.path());
  mgcd::test::expect_pack_failure(r, "none.toml");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(MgcdPackErrors, BadCommandLineAndThreads) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "s.toml", mgcd::test::tiny_scenario());
  mgcd::test::expect_pack_failure(mgcd::test::run_program(kPack, {}, dir.path()), "scenario");
  mgcd::test::expect_pack_failure(
      mgcd::test::run_program(kPack, {(dir / "s.toml").string(), "--threads", "0"}, dir.path()),
      "--threads must be a positive integer");
  mgcd::test::expect_pack_failure(
      mgcd::test::run_program(kPack, {(dir / "s.toml").string(), "--out", (dir / "o").string()},
                              dir.path(), {{"MGCD_THREADS", "many"}}),
      "MGCD_THREADS='many'");
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(MgcdPackErrors, NonEmptyOutputFolderNeedsForce) {
  ScratchDir dir;
  fs::create_directories(dir / "out");
  mgcd::test::write_file(dir / "out" / "notes.txt", "mine");
  const auto r = run_text(dir, mgcd::test::tiny_scenario());
  mgcd::test::expect_pack_failure(r, "is not empty; pass --force");
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir / "out")) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, (std::vector<std::string>{"notes.txt"}));

  // With --force the run goes ahead; files that are not mgcd-pack's stay.
  const auto f = run_text(dir, mgcd::test::tiny_scenario(), {"--force", "--quiet"});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(mgcd::test::read_file(dir / "out" / "notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  // A second forced run into the same folder replaces the first: same frames, no leftovers.
  const auto g = run_text(dir, mgcd::test::tiny_scenario(), {"--force", "--quiet"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_EQ(mgcd::test::listed_frames(dir / "out"), 7u);
  std::size_t frame_files = 0;
  for (const auto& e : fs::directory_iterator(dir / "out" / "frames")) frame_files += e.is_regular_file();
  EXPECT_EQ(frame_files, 7u);
}

TEST(MgcdPackErrors, CorruptTruncatedOrForeignCheckpoint) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "s.toml", mgcd::test::tiny_scenario());
  auto resume = [&](const fs::path& ck, const fs::path& out) {
    return mgcd::test::run_program(
        kPack, {(dir / "s.toml").string(), "--out", out.string(), "--resume", ck.string()},
        dir.path());
  };
  mgcd::test::write_file(dir / "garbage.bin", std::string(200, 'x'));
  mgcd::test::expect_pack_failure(resume(dir / "garbage.bin", dir / "o1"), "garbage.bin");
  mgcd::test::expect_pack_failure(resume(dir / "absent.bin", dir / "o1"), "absent.bin");
  EXPECT_FALSE(fs::exists(dir / "o1"));

  // A real checkpoint, then damaged copies of it.
  const auto ok = mgcd::test::run_program(
      kPack, {(dir / "s.toml").string(), "--out", (dir / "run").string(), "--quiet"}, dir.path());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string bytes = mgcd::test::read_file(dir / "run" / "checkpoint.bin");
  ASSERT_GT(bytes.size(), 1000u);
  mgcd::test::write_file(dir / "cut.bin", bytes.substr(0, bytes.size() / 2));
  mgcd::test::expect_pack_failure(resume(dir / "cut.bin", dir / "o2"), "cut.bin");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  mgcd::test::write_file(dir / "flip.bin", flipped);
  mgcd::test::expect_pack_failure(resume(dir / "flip.bin", dir / "o2"), "flip.bin");
  EXPECT_FALSE(fs::exists(dir / "o2"));

  // A sound checkpoint of another scenario (another seed) is refused by its hash.
  mgcd::test::write_file(dir / "other.toml", "seed = 4\n" + mgcd::test::tiny_scenario().substr(9));
  const auto other = mgcd::test::run_program(
      kPack, {(dir / "other.toml").string(), "--out", (dir / "o3").string(), "--resume",
              (dir / "run" / "checkpoint.bin").string()},
      dir.path());
  mgcd::test::expect_pack_failure(other, "belongs to another scenario");
  EXPECT_FALSE(fs::exists(dir / "o3"));
}

}  // namespace
