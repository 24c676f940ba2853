// Checkpoints: every field of the state survives the file; a run resumed from a file ends
// bitwise where the uninterrupted run ends, at another thread count too; truncated, corrupt,
// foreign and inconsistent files are refused with an error naming the file and the problem.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "../common/dem_scenes.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/checkpoint.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/scenario.hpp"
#include "scratch_dir.hpp"

namespace {
using mgcd::dem::DemParams;
using mgcd::dem::InitialState;
using mgcd::dem::Simulation;
using mgcd::dem::SimulationState;
using mgcd::io::Error;
using mgcd::io::load_checkpoint;
using mgcd::io::save_checkpoint;
using mgcd::test::read_file;
using mgcd::test::ScratchDir;
using mgcd::test::write_file;

// 30 spheres of 2 cm and 120 of 1 cm grown in the paper's box over 1500 steps with random
// initial velocities, then settling with friction on: tangential and wall histories are live,
// the neighbour list is rebuilt many times.
DemParams params() {
  DemParams p;
  p.mu_pp = 0.3;
  p.mu_wall = 0.5;
  p.skin = 0.002;
  p.growing_steps = 1500;
  p.total_steps = 3000;
  return p;
}

InitialState scene() {
  return mgcd::testing::moving_binary_bed(30, 0.02, 120, 0.01, 7, 3, {-0.3, 0.3}, {-0.3, 0.3});
}

Simulation run_to(std::uint64_t steps) {
  Simulation sim(params(), scene());
  const auto status = sim.run(steps);
  EXPECT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(sim.step_count(), steps);
  return sim;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every field of SimulationState, bitwise.
void expect_same_state(const SimulationState& a, const SimulationState& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(std::memcmp(&a.box, &b.box, sizeof a.box), 0);
  const auto& p = a.particles;
  const auto& q = b.particles;
  EXPECT_TRUE(same_bytes(p.position, q.position));
  EXPECT_TRUE(same_bytes(p.velocity, q.velocity));
  EXPECT_TRUE(same_bytes(p.omega, q.omega));
  EXPECT_TRUE(same_bytes(p.force, q.force));
  EXPECT_TRUE(same_bytes(p.torque, q.torque));
  EXPECT_TRUE(same_bytes(p.radius, q.radius));
  EXPECT_TRUE(same_bytes(p.inv_mass, q.inv_mass));
  EXPECT_TRUE(same_bytes(p.inv_inertia, q.inv_inertia));
  EXPECT_TRUE(same_bytes(p.target_radius, q.target_radius));
  EXPECT_TRUE(same_bytes(p.mass, q.mass));
  EXPECT_TRUE(same_bytes(p.inertia, q.inertia));
  EXPECT_TRUE(same_bytes(p.id, q.id));
  EXPECT_TRUE(same_bytes(p.species, q.species));
  EXPECT_TRUE(same_bytes(a.neighbors.pairs, b.neighbors.pairs));
  EXPECT_TRUE(same_bytes(a.neighbors.history, b.neighbors.history));
  EXPECT_TRUE(same_bytes(a.neighbors.ref_position, b.neighbors.ref_position));
  EXPECT_TRUE(same_bytes(a.neighbors.ref_radius, b.neighbors.ref_radius));
  EXPECT_EQ(a.neighbors.builds, b.neighbors.builds);
  EXPECT_EQ(a.neighbors.detector_pairs, b.neighbors.detector_pairs);
  EXPECT_TRUE(same_bytes(a.wall_history, b.wall_history));
  EXPECT_EQ(mgcd::dem::state_hash(a), mgcd::dem::state_hash(b));
}

// The message of the Error that loading `path` throws ("" when it loads).
std::string load_error(const std::filesystem::path& path) {
  try {
    (void)load_checkpoint(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// One saved checkpoint of a settling run (tangential and wall histories non-zero), shared.
class CheckpointFile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim_ = new Simulation(run_to(1800)); }
  static void TearDownTestSuite() {
    delete sim_;
    sim_ = nullptr;
  }
  void SetUp() override {
    file_ = dir_ / "run.ckpt";
    save_checkpoint(file_, sim_->state(), 0xC0FFEE, false);
    bytes_ = read_file(file_);
  }
  void write_bytes(const std::string& b) { write_file(file_, b); }
  // Recomputes the trailing checksum after a deliberate edit (a file that is consistent
  // byte-wise but wrong in content).
  static void reseal(std::string& b) {
    const std::uint64_t sum = mgcd::io::checkpoint_checksum(b.data(), b.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &sum, 8);
  }

  static Simulation* sim_;
  ScratchDir dir_;
  std::filesystem::path file_;
  std::string bytes_;
};
Simulation* CheckpointFile::sim_ = nullptr;

// Offsets in the format (checkpoint.hpp): header 24 bytes, then hash, step, box, n, p.
constexpr std::size_t kVersionAt = 8, kOrderAt = 12, kPayloadAt = 16, kArraysAt = 24 + 8 * 7;

TEST_F(CheckpointFile, RoundTripKeepsEveryField) {
  const SimulationState& s = sim_->state();
  ASSERT_GT(s.neighbors.pairs.size(), 0u);
  bool sliding = false, on_wall = false;
  for (const auto& h : s.neighbors.history) sliding |= h.squaredNorm() > 0.0;
  for (const auto& h : s.wall_history) on_wall |= h.squaredNorm() > 0.0;
  ASSERT_TRUE(sliding && on_wall) << "the scene must exercise both histories";
  const mgcd::io::Checkpoint c = load_checkpoint(file_);
  EXPECT_EQ(c.scenario_hash, 0xC0FFEEu);
  expect_same_state(c.state, s);
  // Exactly the file, nothing beside it (written through a temporary file and renamed).
  EXPECT_EQ(dir_.entries(), std::vector<std::string>{"run.ckpt"});
}

TEST_F(CheckpointFile, RefusesToOverwriteUnlessTold) {
  EXPECT_THROW(save_checkpoint(file_, sim_->state(), 1, false), Error);
  EXPECT_EQ(load_checkpoint(file_).scenario_hash, 0xC0FFEEu);
  save_checkpoint(file_, sim_->state(), 2, true);
  EXPECT_EQ(load_checkpoint(file_).scenario_hash, 2u);
}

TEST_F(CheckpointFile, MissingFileIsAClearError) {
  const std::string e = load_error(dir_ / "nope.ckpt");
  EXPECT_NE(e.find("nope.ckpt"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST_F(CheckpointFile, TruncatedFilesAreRefused) {
  const std::size_t size = bytes_.size();
  for (std::size_t keep :
       {std::size_t{0}, std::size_t{5}, std::size_t{8}, std::size_t{20}, std::size_t{24},
        std::size_t{100}, size / 3, size / 2, size - 9, size - 8, size - 1}) {
    SCOPED_TRACE("kept " + std::to_string(keep) + " of " + std::to_string(size) + " bytes");
    write_bytes(bytes_.substr(0, keep));
    const std::string e = load_error(file_);
    EXPECT_NE(e.find("run.ckpt"), std::string::npos) << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  }
}

TEST_F(CheckpointFile, TrailingBytesAreRefused) {
  write_bytes(bytes_ + "x");
  const std::string e = load_error(file_);
  EXPECT_NE(e.find("inconsistent"), std::string::npos) << e;
}

TEST_F(CheckpointFile, AFlippedByteIsAChecksumMismatch) {
  // Anywhere after the header: scenario hash, step, sizes, array headers, data, the checksum.
  const std::size_t size = bytes_.size();
  for (std::size_t at : {std::size_t{24}, std::size_t{32}, std::size_t{60}, std::size_t{64},
                         kArraysAt, kArraysAt + 3, kArraysAt + 12, size / 2, size - 20, size - 1}) {
    SCOPED_TRACE("byte " + std::to_string(at));
    std::string b = bytes_;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    write_bytes(b);
    const std::string e = load_error(file_);
    EXPECT_NE(e.find("run.ckpt"), std::string::npos) << e;
    EXPECT_NE(e.find("checksum mismatch"), std::string::npos) << e;
  }
}

TEST_F(CheckpointFile, WrongMagicIsNotACheckpoint) {
  for (std::size_t at : {0, 3, 7}) {
    std::string b = bytes_;
    b[at] = 'x';
    write_bytes(b);
    const std::string e = load_error(file_);
    EXPECT_NE(e.find("not an mgcd checkpoint (bad magic)"), std::string::npos) << e;
  }
  write_bytes("hello");  // shorter than the magic, and not it
  EXPECT_NE(load_error(file_).find("bad magic"), std::string::npos);
}

TEST_F(CheckpointFile, OtherVersionsAreUnsupported) {
  std::string b = bytes_;
  const std::uint32_t v = mgcd::io::kCheckpointVersion + 1;
  std::memcpy(b.data() + kVersionAt, &v, 4);
  reseal(b);
  write_bytes(b);
  const std::string e = load_error(file_);
  EXPECT_NE(e.find("format version 2"), std::string::npos) << e;
  EXPECT_NE(e.find("unsupported version"), std::string::npos) << e;
}

TEST_F(CheckpointFile, OtherByteOrderIsRefused) {
  std::string b = bytes_;
  const std::uint32_t swapped = 0x04030201u;
  std::memcpy(b.data() + kOrderAt, &swapped, 4);
  write_bytes(b);
  EXPECT_NE(load_error(file_).find("other byte order"), std::string::npos);
}

TEST_F(CheckpointFile, CorruptPayloadSizeIsRefused) {
  std::string b = bytes_;
  std::uint64_t payload;
  std::memcpy(&payload, b.data() + kPayloadAt, 8);
  payload += 1000;
  std::memcpy(b.data() + kPayloadAt, &payload, 8);
  write_bytes(b);
  const std::string e = load_error(file_);
  EXPECT_NE(e.find("its header announces"), std::string::npos) << e;
}

TEST_F(CheckpointFile, InconsistentSizesWithAValidChecksumAreRefused) {
  const std::size_t n = sim_->particles().size();
  {  // the position array claims one particle fewer than the header
    std::string b = bytes_;
    const std::uint64_t count = n - 1;
    std::memcpy(b.data() + kArraysAt, &count, 8);
    reseal(b);
    write_bytes(b);
    const std::string e = load_error(file_);
    EXPECT_NE(e.find("inconsistent sizes: array 'position' holds " + std::to_string(n - 1)),
              std::string::npos)
        << e;
  }
  {  // the element size of the position array is wrong
    std::string b = bytes_;
    const std::uint32_t elem = 16;
    std::memcpy(b.data() + kArraysAt + 8, &elem, 4);
    reseal(b);
    write_bytes(b);
    EXPECT_NE(load_error(file_).find("inconsistent sizes"), std::string::npos);
  }
  {  // a listed pair names a particle beyond n
    SimulationState s = sim_->state();
    s.neighbors.pairs[0].j = static_cast<std::uint32_t>(n + 5);
    save_checkpoint(file_, s, 0, true);
    const std::string e = load_error(file_);
    EXPECT_NE(e.find("listed pair 0"), std::string::npos) << e;
  }
}

TEST_F(CheckpointFile, InMemoryReaderMatchesTheFileReader) {
  const mgcd::io::Checkpoint a = load_checkpoint(file_);
  const mgcd::io::Checkpoint b = mgcd::io::parse_checkpoint(bytes_, "mem.ckpt");
  EXPECT_EQ(b.scenario_hash, a.scenario_hash);
  expect_same_state(b.state, a.state);
  for (const std::size_t keep : {std::size_t{0}, std::size_t{23}, bytes_.size() / 2}) {
    try {
      (void)mgcd::io::parse_checkpoint(bytes_.substr(0, keep), "mem.ckpt");
      ADD_FAILURE() << "a truncated checkpoint loaded";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("'mem.ckpt'"), std::string::npos) << e.what();
    }
  }
}

// A state no run continues from is refused even when its checksum is right (what the fuzz
// target tests/fuzz/fuzz_checkpoint.cpp builds: resealed mutations). Before, it loaded and
// the resumed run went on from NaN or from a particle of zero mass.
TEST_F(CheckpointFile, NonFiniteOrNonPositiveValuesAreRefused) {
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  auto refused = [&](auto&& edit, const std::string& says) {
    SimulationState s = sim_->state();
    edit(s);
    save_checkpoint(file_, s, 0, true);
    const std::string e = load_error(file_);
    EXPECT_NE(e.find("invalid value: " + says), std::string::npos) << e;
  };
  refused([&](SimulationState& s) { s.particles.position[3].y() = nan; }, "position[3]");
  refused([&](SimulationState& s) { s.particles.velocity[0].x() = INFINITY; }, "velocity[0]");
  refused([&](SimulationState& s) { s.particles.mass[1] = 0.0; }, "mass[1] = 0");
  refused([&](SimulationState& s) { s.particles.inv_mass[2] = -1.0; }, "inv_mass[2] = -1");
  refused([&](SimulationState& s) { s.particles.target_radius[4] = 0.0; }, "target_radius[4]");
  refused([&](SimulationState& s) { s.particles.radius[4] = -0.01; }, "radius[4]");
  refused([&](SimulationState& s) { s.neighbors.history[0].z() = nan; }, "history[0]");
  refused([&](SimulationState& s) { s.wall_history[5].x() = nan; }, "wall_history[5]");
  refused([&](SimulationState& s) { s.box.ly = nan; }, "box ly");
}

// The uninterrupted run and the run stopped at `stop`, saved, loaded and continued.
void expect_resume_bitwise(std::uint64_t stop, int threads_before, int threads_after) {
  const std::uint64_t end = params().total_steps;
  SimulationState whole;
  {
    mgcd::par::ThreadLimit limit(threads_before);
    whole = run_to(end).state();
  }
  ScratchDir dir;
  {
    mgcd::par::ThreadLimit limit(threads_before);
    Simulation first = run_to(stop);
    save_checkpoint(dir / "stop.ckpt", first.state(), 42, false);
  }
  mgcd::io::Checkpoint c = load_checkpoint(dir / "stop.ckpt");
  EXPECT_EQ(c.state.step, stop);
  mgcd::par::ThreadLimit limit(threads_after);
  Simulation resumed(params(), std::move(c.state));
  const auto status = resumed.run(end - stop);
  ASSERT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(resumed.step_count(), end);
  expect_same_state(resumed.state(), whole);
}

TEST(CheckpointResume, InTheGrowingStageIsBitwiseIdentical) { expect_resume_bitwise(700, 0, 0); }

TEST(CheckpointResume, InTheSettlingStageIsBitwiseIdentical) { expect_resume_bitwise(2100, 0, 0); }

TEST(CheckpointResume, WithAnotherThreadCountIsBitwiseIdentical) {
  expect_resume_bitwise(1600, 2, 1);
  expect_resume_bitwise(1100, 1, 2);
}

TEST(CheckpointChecksum, IsXxh64) {
  // Reference values of XXH64 with seed 0 (xxHash's own test vectors).
  EXPECT_EQ(mgcd::io::checkpoint_checksum("", 0), 0xEF46DB3751D8E999ull);
  EXPECT_EQ(mgcd::io::checkpoint_checksum("abc", 3), 0x44BC2CF5AD770999ull);
  const std::string s = "Nobody inspects the spammish repetition";
  EXPECT_EQ(mgcd::io::checkpoint_checksum(s.data(), s.size()), 0xFBCEA83C8A378BF1ull);
}

// data/checkpoint_v1.bin was written by mgcd-pack (format version 1, the checksum then our own
// XXH64 code) from data/checkpoint_v1.toml: 80 spheres at step 30,000, 23 touching pairs and
// 16 wall contacts. It must load unchanged, with the state mgcd-pack's summary.json reported.
TEST(OldCheckpoint, Version1FileStillLoads) {
  const std::filesystem::path dir = MGCD_TEST_DATA_DIR;
  const mgcd::io::Checkpoint c = mgcd::io::load_checkpoint(dir / "checkpoint_v1.bin");
  EXPECT_EQ(c.state.step, 30000u);
  EXPECT_EQ(c.state.particles.size(), 80u);
  EXPECT_EQ(mgcd::dem::state_hash(c.state), 0x8bb900bb85cbed1cull);
  const mgcd::io::Scenario sc = mgcd::io::load_scenario(dir / "checkpoint_v1.toml");
  // Written before run extension: it carries the format-1 hash, which the scenario still
  // computes (legacy_hash), and it may be resumed under that scenario.
  EXPECT_EQ(c.scenario_hash, sc.legacy_hash);
  EXPECT_EQ(c.scenario_hash, 0x2718ebd1b107639full);
  EXPECT_NE(sc.physics_hash, sc.legacy_hash);
  EXPECT_NO_THROW(mgcd::io::check_resume_hash(c.scenario_hash, sc, dir / "checkpoint_v1.bin"));
  // And it resumes: the run goes on from there under the same scenario.
  mgcd::dem::DemParams p = sc.params;
  p.total_steps = 30200;
  Simulation sim(p, c.state);
  const auto status = sim.run_to_end();
  EXPECT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(sim.step_count(), 30200u);
}

}  // namespace
