#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "mgcd/core/workloads.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/csv.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/npy.hpp"
#include "scratch_dir.hpp"

namespace {
using mgcd::io::AtomicFile;
using mgcd::io::Error;
using Names = std::vector<std::string>;

// Caps the size of files this process may write (RLIMIT_FSIZE), so that a write fails part way
// the way a full disk makes it fail. SIGXFSZ is ignored so the write returns EFBIG instead.
class FileSizeCap {
 public:
  explicit FileSizeCap(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = signal(SIGXFSZ, SIG_IGN);
    rlimit cap = saved_;
    cap.rlim_cur = bytes;
    if (setrlimit(RLIMIT_FSIZE, &cap) != 0) throw std::runtime_error("setrlimit failed");
  }
  ~FileSizeCap() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit saved_{};
  sighandler_t old_handler_ = SIG_DFL;
};

std::vector<mgcd::Aabb> many_boxes() {
  return mgcd::workloads::scatter(mgcd::workloads::monosize(20000, 1.0), 0.1, 3).boxes;
}
}  // namespace

TEST(AtomicFile, CommitMovesTheFileIntoPlaceAndLeavesNoTemporary) {
  mgcd::test::ScratchDir dir;
  {
    AtomicFile f(dir / "out.txt", false);
    f.write("hello\n");
    EXPECT_EQ(dir.entries().size(), 1u);  // only the temporary file so far
    EXPECT_NE(dir.entries()[0], "out.txt");
    f.commit();
  }
  EXPECT_EQ(dir.entries(), Names{"out.txt"});
  EXPECT_EQ(mgcd::test::read_file(dir / "out.txt"), "hello\n");
}

TEST(AtomicFile, AnAbandonedWriteLeavesNothing) {
  mgcd::test::ScratchDir dir;
  try {
    AtomicFile f(dir / "out.txt", false);
    f.write("partial");
    throw std::runtime_error("writer failed half way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, RefusesToOverwriteUnlessTold) {
  mgcd::test::ScratchDir dir;
  mgcd::test::write_file(dir / "out.txt", "old");
  try {
    AtomicFile f(dir / "out.txt", false);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
  EXPECT_EQ(mgcd::test::read_file(dir / "out.txt"), "old");
  {
    AtomicFile f(dir / "out.txt", true);
    f.write("new");
    f.commit();
  }
  EXPECT_EQ(mgcd::test::read_file(dir / "out.txt"), "new");
  EXPECT_EQ(dir.entries(), Names{"out.txt"});
}

TEST(AtomicFile, AFailingWriteLeavesNoOutputAndKeepsTheOldFile) {
  mgcd::test::ScratchDir dir;
  const std::vector<mgcd::Aabb> boxes = many_boxes();  // about 1 MB as CSV, 1 MB as .npy
  mgcd::test::write_file(dir / "kept.npy", "old contents");
  {
    const FileSizeCap cap(64 * 1024);
    EXPECT_THROW(mgcd::io::write_boxes_csv(dir / "new.csv", boxes, false), Error);
    EXPECT_THROW(mgcd::io::write_boxes_npy(dir / "new.npy", boxes, false), Error);
    EXPECT_THROW(mgcd::io::write_boxes_npy(dir / "kept.npy", boxes, true), Error);
  }
  EXPECT_EQ(dir.entries(), Names{"kept.npy"});
  EXPECT_EQ(mgcd::test::read_file(dir / "kept.npy"), "old contents");
  // Without the cap the same write succeeds: the failure above was the write's, not the data's.
  mgcd::io::write_boxes_csv(dir / "new.csv", boxes, false);
  EXPECT_EQ(mgcd::io::read_boxes_csv(dir / "new.csv").size(), boxes.size());
}

TEST(AtomicFile, AMissingFolderOrADirectoryInTheWayIsAnError) {
  mgcd::test::ScratchDir dir;
  EXPECT_THROW(mgcd::io::write_boxes_csv(dir / "no/such/dir/b.csv", many_boxes(), false), Error);
  std::filesystem::create_directory(dir / "taken.csv");
  EXPECT_THROW(mgcd::io::write_boxes_csv(dir / "taken.csv", many_boxes(), true), Error);
  EXPECT_EQ(dir.entries(), Names{"taken.csv"});
  EXPECT_TRUE(std::filesystem::is_directory(dir / "taken.csv"));
}

TEST(AtomicFile, DiscardAndCommitAreFinal) {
  mgcd::test::ScratchDir dir;
  AtomicFile f(dir / "out.txt", false);
  f.write("x");
  f.discard();
  EXPECT_TRUE(dir.entries().empty());
  EXPECT_THROW(f.commit(), Error);
  EXPECT_TRUE(dir.entries().empty());
}

// What a writer killed mid-write leaves (".NAME.tmp.PID.N" of a dead process) is removed; the
// temporary files of a live writer and every other name stay. (Found by the kill-and-resume
// soak: 20 kills left 20 such files in a run folder, each up to a checkpoint's size.)
TEST(AtomicFile, StaleTemporariesOfDeadWritersAreRemoved) {
  mgcd::test::ScratchDir dir;
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  const std::string dead = std::to_string(child), live = std::to_string(getpid());
  for (const std::string& name :
       Names{".checkpoint.bin.tmp." + dead + ".3", ".series.pvd.tmp." + dead + ".17",
             ".history.csv.tmp." + live + ".2", "checkpoint.bin", ".checkpoint.bin.tmp." + dead,
             ".x.tmp.abc.1", "frame.tmp." + dead + ".1"})
    mgcd::test::write_file(dir / name, "partial");
  EXPECT_EQ(mgcd::io::remove_stale_temporaries(dir.path()), 2u);
  Names left = dir.entries();
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (Names{".checkpoint.bin.tmp." + dead, ".history.csv.tmp." + live + ".2",
                         ".x.tmp.abc.1", "checkpoint.bin", "frame.tmp." + dead + ".1"}));
  EXPECT_EQ(mgcd::io::remove_stale_temporaries(dir / "missing"), 0u);
}
