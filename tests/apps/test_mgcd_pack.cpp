// mgcd-pack end to end: a tiny scenario's run folder (summary keys, frame count and times,
// checkpoint, levels), the thread rule (and more threads than the process may run on), a
// blow-up (exit 3), --tune-threads.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <sched.h>

#include <cmath>

#include "mgcd/io/checkpoint.hpp"
#include "mgcd/io/scenario.hpp"
#include "test_mgcd_pack_util.hpp"

namespace {

using mgcd::test::kPack;
using mgcd::test::ScratchDir;
namespace fs = std::filesystem;

TEST(MgcdPack, TinyScenarioWritesACompleteRunFolder) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "tiny.toml", mgcd::test::tiny_scenario());
  const fs::path out = dir / "run";
  const auto r = mgcd::test::run_program(kPack, {(dir / "tiny.toml").string(), "--out", out.string(),
                                                 "--threads", "2"},
                                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("done: reached total_steps"), std::string::npos) << r.err;

  const nlohmann::json s = mgcd::test::read_json(out / "summary.json");
  for (const char* key :
       {"version", "scenario", "scenario_hash", "state_hash", "end", "end_message", "exit_code",
        "particles", "steps", "total_steps", "growing_steps", "simulated_time",
        "resumed_from_step", "threads", "wall_seconds", "steps_per_second",
        "particle_steps_per_second", "split_steps", "stage_seconds", "packing_density", "profile",
        "kinetic_energy", "kinetic_energy_translational", "kinetic_energy_rotational", "contacts", "max_overlap", "neighbor_builds", "frames", "checkpoint",
        "warnings"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["version"], MGCD_VERSION);
  EXPECT_EQ(s["end"], "step limit");
  EXPECT_EQ(s["exit_code"], 0);
  EXPECT_EQ(s["particles"], 300);
  EXPECT_EQ(s["steps"], 6000);
  EXPECT_EQ(s["threads"], 2);
  EXPECT_EQ(s["split_steps"], 0) << "300 spheres on 2 threads: too small a step to split";
  EXPECT_TRUE(s["resumed_from_step"].is_null());
  EXPECT_NEAR(s["simulated_time"].get<double>(), 0.06, 1e-12);
  EXPECT_GT(s["particle_steps_per_second"].get<double>(), 0.0);
  // The process's peak memory: at least the particles' own arrays, far below a gigabyte here.
  ASSERT_TRUE(s["peak_rss_bytes"].is_number()) << s["peak_rss_bytes"];
  EXPECT_GT(s["peak_rss_bytes"].get<double>(), 300.0 * 100.0);
  EXPECT_LT(s["peak_rss_bytes"].get<double>(), 1e9);
  EXPECT_NEAR(s["peak_rss_bytes_per_particle"].get<double>(),
              s["peak_rss_bytes"].get<double>() / 300.0, 1e-6);
  EXPECT_DOUBLE_EQ(s["kinetic_energy"].get<double>(),
                   s["kinetic_energy_translational"].get<double>() +
                       s["kinetic_energy_rotational"].get<double>());
  for (const char* stage : {"detect", "forces", "gather", "integrate", "output", "other"})
    EXPECT_GE(s["stage_seconds"][stage].get<double>(), 0.0) << stage;
  const double phi = s["packing_density"]["value"].get<double>();
  EXPECT_GT(phi, 0.1);
  EXPECT_LT(phi, 0.75);
  const auto& prof = s["profile"];
  EXPECT_EQ(prof["dz"].get<double>(), 0.05);  // the largest radius
  ASSERT_EQ(prof["phi"].size(), prof["z_lo"].size());
  EXPECT_GT(prof["phi"].size(), 3u);
  for (const auto& v : prof["phi"]) {
    EXPECT_GE(v.get<double>(), 0.0);
    EXPECT_LE(v.get<double>(), 1.0);
  }

  // The hash of the scenario as parsed here, in the summary and the checkpoint.
  const mgcd::io::Scenario sc = mgcd::io::load_scenario(dir / "tiny.toml");
  EXPECT_EQ(s["scenario_hash"], mgcd::io::hash_hex(sc.physics_hash));
  const mgcd::io::Checkpoint ck = mgcd::io::load_checkpoint(out / "checkpoint.bin");
  EXPECT_EQ(ck.scenario_hash, sc.physics_hash);
  EXPECT_EQ(ck.state.step, 6000u);
  EXPECT_EQ(s["checkpoint"]["step"], 6000);
  EXPECT_EQ(s["state_hash"], mgcd::io::hash_hex(mgcd::dem::state_hash(ck.state)));

  // Frames at steps 0, 1000, ..., 6000 with their real times.
  const auto frames = mgcd::io::read_pvd(out / "series.pvd");
  ASSERT_EQ(frames.size(), 7u);
  EXPECT_EQ(s["frames"], 7);
  for (std::size_t k = 0; k < frames.size(); ++k)
    EXPECT_NEAR(frames[k].time, static_cast<double>(k) * 1000 * 1e-5, 1e-12) << k;
  mgcd::test::expect_complete_series(out);
  EXPECT_TRUE(fs::exists(out / "box.vtu"));

  // history.csv: a row every 1,000 steps (the default), the last one the summary's state.
  const auto rows = mgcd::test::read_csv_rows(out / "history.csv");
  ASSERT_EQ(rows.size(), 7u);  // header + steps 1000 .. 6000
  EXPECT_EQ(rows[0].size(), 15u);
  EXPECT_EQ(rows[0][0], "step");
  EXPECT_EQ(rows[0][10], "packing_density");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 15u) << k;
    EXPECT_EQ(std::stoull(rows[k][0]), 1000 * k);
    EXPECT_EQ(rows[k][2], k < 4 ? "growing" : "settling") << k;  // grown at 4,000
  }
  EXPECT_NEAR(std::stod(rows.back()[10]), phi, 1e-6);
  EXPECT_NEAR(std::stod(rows.back()[3]), s["kinetic_energy"].get<double>(),
              1e-8 * s["kinetic_energy"].get<double>());
  const nlohmann::json levels = mgcd::test::read_json(out / "levels.json");
  EXPECT_EQ(levels["n"], 300);
  ASSERT_FALSE(levels["levels"].empty());
  // The plan of the full-size spheres (diameter 0.1 m), not of the growing stage's first build.
  for (const auto& level : levels["levels"]) EXPECT_GE(level["cell_size"].get<double>(), 0.1);
}

// Eq. 17's plane hangs under the bed's top: a sphere in flight high above does not move it.

// More threads asked for than the process may run on (here its CPU affinity cut to one CPU, as
// `mpirun -np 1` binds it): the run uses the CPUs it has and says so, on stderr and in
// summary.json; with its CPUs back, no such warning.
TEST(MgcdPack, MoreThreadsThanItsCpusRunWhatTheyMayAndSaySo) {
  cpu_set_t all;
  ASSERT_EQ(sched_getaffinity(0, sizeof all, &all), 0);
  if (CPU_COUNT(&all) < 2) GTEST_SKIP() << "this process may run on one CPU only";
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &all)) {
      CPU_SET(c, &one);
      break;
    }
  ScratchDir dir;
  mgcd::test::write_file(dir / "tiny.toml", mgcd::test::tiny_scenario());
  const std::string asked = "2 threads were asked for, but this process may run on 1 CPU";
  mgcd::test::ProgramResult r;
  {
    // (The spawned program inherits this thread's CPU affinity.)
    struct Restore {
      cpu_set_t mask;
      ~Restore() { sched_setaffinity(0, sizeof mask, &mask); }
    } restore{all};
    ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
    r = mgcd::test::run_program(
        kPack, {(dir / "tiny.toml").string(), "--out", (dir / "one").string(), "--threads", "2"},
        dir.path());
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(asked), std::string::npos) << r.err;
  const nlohmann::json s = mgcd::test::read_json(dir / "one" / "summary.json");
  EXPECT_EQ(s["threads"], 1);
  bool listed = false;
  for (const auto& w : s["warnings"]) listed = listed || w.get<std::string>().find(asked) == 0;
  EXPECT_TRUE(listed) << s["warnings"];

  const auto free = mgcd::test::run_program(
      kPack, {(dir / "tiny.toml").string(), "--out", (dir / "two").string(), "--threads", "2"},
      dir.path());
  ASSERT_EQ(free.exit_code, 0) << free.err;
  EXPECT_EQ(free.err.find("threads were asked for"), std::string::npos) << free.err;
  EXPECT_EQ(mgcd::test::read_json(dir / "two" / "summary.json")["threads"], 2);
}
TEST(MgcdPack, AnAirborneSphereDoesNotMoveTheMeasuringPlane) {
  ScratchDir dir;
  std::string csv = "x,y,z,r,vx,vy,vz\n";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)  // nine spheres resting on the floor (0.1 mm overlap)
      csv += fmt::format("{},{},0.0499,0.05,0,0,0\n", 0.1 + 0.2 * i, 0.1 + 0.2 * j);
  csv += "0.3,0.3,0.8,0.05,0,0,0\n";  // and one in the air
  mgcd::test::write_file(dir / "bed.csv", csv);
  mgcd::test::write_file(dir / "bed.toml",
                         "[box]\nlx = 0.6\nly = 0.6\nheight = 1.0\n[initial]\nfile = \"bed.csv\"\n"
                         "[run]\ngrowing_steps = 0\ntotal_steps = 10\n[measure]\nbelow_top = 0.05\n"
                         "[output]\nframe_interval = 0\nprogress_interval = 0\n");
  const auto r = mgcd::test::run_program(
      kPack, {(dir / "bed.toml").string(), "--out", (dir / "run").string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json pd = mgcd::test::read_json(dir / "run" / "summary.json")["packing_density"];
  EXPECT_EQ(pd["airborne"], 1);
  EXPECT_NEAR(pd["highest_top"].get<double>(), 0.85, 1e-3);
  EXPECT_NEAR(pd["top"].get<double>(), 0.0999, 1e-4);
  EXPECT_NEAR(pd["plane"].get<double>(), 0.0499, 1e-4);
  // Nine (nearly) half spheres in 0.6 x 0.6 x 0.0499 m: 0.131. (Under the flier's top the
  // plane would be at 0.8 m and the density ~0.017.)
  EXPECT_NEAR(pd["value"].get<double>(), 9 * 0.5 * (4.0 / 3.0) * M_PI * 0.05 * 0.05 * 0.05 /
                                             (0.36 * 0.0499), 0.005);
}

TEST(MgcdPack, ThreadRule) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "tiny.toml", mgcd::test::tiny_scenario() + "");
  const auto env = mgcd::test::run_program(
      kPack, {(dir / "tiny.toml").string(), "--out", (dir / "a").string(), "--quiet"}, dir.path(),
      {{"MGCD_THREADS", "1"}});
  ASSERT_EQ(env.exit_code, 0) << env.err;
  EXPECT_EQ(mgcd::test::read_json(dir / "a" / "summary.json")["threads"], 1);
  const auto cli = mgcd::test::run_program(
      kPack, {(dir / "tiny.toml").string(), "--out", (dir / "b").string(), "--quiet", "--threads", "2"},
      dir.path(), {{"MGCD_THREADS", "1"}});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const nlohmann::json b = mgcd::test::read_json(dir / "b" / "summary.json");
  EXPECT_EQ(b["threads"], 2);
  // Bitwise the same result at 1 and 2 threads.
  EXPECT_EQ(b["state_hash"], mgcd::test::read_json(dir / "a" / "summary.json")["state_hash"]);
  // --quiet: no progress or info lines.
  EXPECT_EQ(cli.err.find("info"), std::string::npos) << cli.err;
}

TEST(MgcdPack, BlowUpExitsThreeAndKeepsConsistentOutputs) {
  ScratchDir dir;
  // Radii grown over 1,500 steps: far too fast for this stiffness, the overlap guard fires.
  std::string text = mgcd::test::tiny_scenario();
  text.replace(text.find("growing_steps = 4000"), 20, "growing_steps = 1500");
  text.replace(text.find("checkpoint_interval = 2000"), 26, "checkpoint_interval = 500");
  mgcd::test::write_file(dir / "blow.toml", text);
  const fs::path out = dir / "run";
  const auto r = mgcd::test::run_program(kPack, {(dir / "blow.toml").string(), "--out", out.string()},
                                         dir.path());
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("mgcd-pack: error: the simulation blew up: overlap runaway at step"),
            std::string::npos)
      << r.err;
  const nlohmann::json s = mgcd::test::read_json(out / "summary.json");
  EXPECT_EQ(s["end"], "error");
  EXPECT_EQ(s["exit_code"], 3);
  // The last good checkpoint stays, at a multiple of the interval before the blow-up.
  const auto ck = mgcd::io::load_checkpoint(out / "checkpoint.bin");
  EXPECT_EQ(ck.state.step % 500, 0u);
  EXPECT_LT(ck.state.step, s["steps"].get<std::uint64_t>());
  EXPECT_GE(mgcd::test::listed_frames(out), 1u);
  mgcd::test::expect_complete_series(out);
}

TEST(MgcdPack, TuneThreadsPrintsTheTableAndWritesNothing) {
  ScratchDir dir;
  mgcd::test::write_file(dir / "tiny.toml", mgcd::test::tiny_scenario());
  const auto r = mgcd::test::run_program(
      kPack, {(dir / "tiny.toml").string(), "--tune-threads", "--threads", "2", "--out",
              (dir / "never").string()},
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("threads      steps/s  speedup  efficiency"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n      1 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n      2 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  1.00 "), std::string::npos) << r.out;  // speedup of 1 thread
  EXPECT_NE(r.out.find("recommended: --threads "), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "never"));
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"tiny.toml"}));
}

}  // namespace
