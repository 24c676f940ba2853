// Initial states from files (CSV, LAMMPS data as the peers' gen_init.py writes them), alone and
// through a scenario's [initial] table; and the shipped scenarios.
#include <gtest/gtest.h>

#include <string>

#include "mgcd/io/error.hpp"
#include "mgcd/io/initial_files.hpp"
#include "mgcd/io/scenario.hpp"
#include "scratch_dir.hpp"

namespace {

using mgcd::dem::Vec3d;
using mgcd::io::Error;
namespace fs = std::filesystem;

#define EXPECT_HAS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

// gen_init.py's layout: title, counts, bounds, Atoms (id type diameter density x y z),
// Velocities (id vx vy vz wx wy wz).
constexpr const char* kLammps = R"(DEM benchmark initial state

3 atoms
3 atom types

-0.5 0.5 xlo xhi
0.0 1.000000000 ylo yhi
0.0 2.1 zlo zhi

Atoms # sphere

1 1 0.1 7800.0 0.1 0.2 0.3
3 2 0.01 7800.0 -0.2 0.5 0.05
2 1 0.1 7800.0 0.4 0.9 1.0

Velocities

2 0.5 0 0 0 0 1
1 -0.1 0.2 0.3 0 0 0
3 0 0 -1 0 0 0
)";

std::string lammps_error(const std::string& text) {
  try {
    (void)mgcd::io::parse_lammps_data(text, "data.M");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string csv_error(const std::string& text) {
  try {
    (void)mgcd::io::parse_initial_csv(text, "init.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const std::size_t p = s.find(from);
  if (p == std::string::npos) throw std::runtime_error("test text lacks " + from);
  return s.replace(p, from.size(), to);
}

TEST(InitialFiles, LammpsDataAsGenInitWritesIt) {
  const mgcd::io::LammpsData d = mgcd::io::parse_lammps_data(kLammps, "data.M");
  const auto& s = d.state;
  ASSERT_EQ(s.position.size(), 3u);
  EXPECT_EQ(d.atom_types, 3u);
  EXPECT_EQ(s.box.lx, 1.0);
  EXPECT_EQ(s.box.ly, 1.0);
  EXPECT_EQ(s.box.height, 2.1);
  EXPECT_EQ(s.id, (std::vector<std::uint64_t>{1, 3, 2}));
  EXPECT_EQ(s.species, (std::vector<std::uint32_t>{0, 1, 0}));
  EXPECT_EQ(s.radius[1], 0.005);
  EXPECT_EQ(s.position[1], Vec3d(-0.2 + 0.5, 0.5, 0.05));  // x shifted by -xlo
  EXPECT_EQ(s.velocity[0], Vec3d(-0.1, 0.2, 0.3));
  EXPECT_EQ(s.velocity[2], Vec3d(0.5, 0.0, 0.0));
  EXPECT_EQ(s.omega[2], Vec3d(0.0, 0.0, 1.0));
  EXPECT_EQ(d.density, (std::vector<double>{7800.0, 7800.0, 7800.0}));
}

TEST(InitialFiles, LammpsImageFlagsUnwrap) {
  const std::string t = replace(kLammps, "1 1 0.1 7800.0 0.1 0.2 0.3", "1 1 0.1 7800.0 0.1 0.2 0.3 1 -1 0");
  const auto d = mgcd::io::parse_lammps_data(
      replace(replace(t, "3 2 0.01 7800.0 -0.2 0.5 0.05", "3 2 0.01 7800.0 -0.2 0.5 0.05 0 0 0"),
              "2 1 0.1 7800.0 0.4 0.9 1.0", "2 1 0.1 7800.0 0.4 0.9 1.0 0 0 0"),
      "data.M");
  EXPECT_DOUBLE_EQ(d.state.position[0].x(), 0.1 + 1.0 + 0.5);
  EXPECT_DOUBLE_EQ(d.state.position[0].y(), 0.2 - 1.0);
}

TEST(InitialFiles, LammpsErrorsNameFileAndLine) {
  EXPECT_HAS(lammps_error(replace(kLammps, "3 atoms", "4 atoms")),
             "the Atoms section (line 10) has 3 rows, the header says 4 atoms");
  EXPECT_HAS(lammps_error(replace(kLammps, "0.01 7800.0 -0.2", "0.01 7800.0")),
             "'data.M' line 13: expected 7 or 10 columns");
  EXPECT_HAS(lammps_error(replace(kLammps, "0.01 7800.0 -0.2", "-0.01 7800.0 -0.2")),
             "line 13: diameter -0.01 must be finite and > 0");
  EXPECT_HAS(lammps_error(replace(kLammps, "3 2 0.01", "1 2 0.01")), "line 13: atom id 1 appears twice");
  EXPECT_HAS(lammps_error(replace(kLammps, "3 0 0 -1", "9 0 0 -1")),
             "atom id 9 is not in the Atoms section");
  EXPECT_HAS(lammps_error(replace(kLammps, "0.0 2.1 zlo zhi", "")), "no 'zlo zhi' line");
  EXPECT_HAS(lammps_error(replace(kLammps, "Atoms # sphere", "Atoms # atomic")),
             "atom style 'atomic' is not supported");
  EXPECT_HAS(lammps_error(replace(kLammps, "Velocities", "Bonds")), "section 'Bonds' is not supported");
  EXPECT_HAS(lammps_error(replace(kLammps, "3 2 0.01", "3 7 0.01")), "atom type 7 is outside 1..3");
  EXPECT_HAS(lammps_error(replace(kLammps, "0.4 0.9 1.0", "0.4 zz 1.0")), "line 14");
  EXPECT_HAS(lammps_error("title\n"), "no 'N atoms' line");
}

// Found by fuzzing (tests/fuzz/fuzz_lammps_data.cpp): a header count the file cannot hold made
// the reader reserve for it (1844674407 atoms: 44 GB) before reading a row.
TEST(InitialFiles, LammpsAtomCountBeyondTheFileIsRefusedBeforeAllocating) {
  EXPECT_HAS(lammps_error(replace(kLammps, "3 atoms", "1844674407 atoms")),
             "'data.M' line 3: the header says 1844674407 atoms, but the file's");
  EXPECT_HAS(lammps_error(replace(kLammps, "3 atoms", "4294967294 atoms")), "hold at most");
}

TEST(InitialFiles, Csv) {
  const auto s = mgcd::io::parse_initial_csv("x,y,z,r,vx,vy,vz\n0.1,0.2,0.3,0.05,1,2,3\n0.5,0.5,0.5,0.01,0,0,0\n", "init.csv");
  ASSERT_EQ(s.position.size(), 2u);
  EXPECT_EQ(s.position[0], Vec3d(0.1, 0.2, 0.3));
  EXPECT_EQ(s.radius[1], 0.01);
  EXPECT_EQ(s.velocity[0], Vec3d(1, 2, 3));
  const auto p = mgcd::io::parse_initial_csv("x,y,z,r\n0.1,0.2,0.3,0.05\n", "init.csv");
  EXPECT_TRUE(p.velocity.empty());
  EXPECT_HAS(csv_error("x,y,z,radius\n1,2,3,4\n"), "header must be 'x,y,z,r,vx,vy,vz'");
  EXPECT_HAS(csv_error("x,y,z,r\n1,2,3,0\n"), "'init.csv' line 2: field 'r': radius 0 must be");
  EXPECT_HAS(csv_error("x,y,z,r\n1,2,3,0.1\n1,2,3\n"), "line 3: expected 4 fields, found 3");
  EXPECT_HAS(csv_error("x,y,z,r\n"), "no particles");
}

TEST(InitialFiles, ScenarioWithLammpsFile) {
  mgcd::test::ScratchDir dir;
  fs::create_directories(dir / "data");
  mgcd::test::write_file(dir / "data" / "data.M", kLammps);
  mgcd::test::write_file(dir / "peer.toml",
                         "[initial]\nfile = \"data/data.M\"\n[run]\ngrowing_steps = 0\n"
                         "[material]\ndamping = \"dashpot\"\nrestitution = 0.3\n");
  const mgcd::io::Scenario sc = mgcd::io::load_scenario(dir / "peer.toml");
  ASSERT_TRUE(sc.initial.has_value());
  EXPECT_EQ(sc.initial->format, mgcd::io::InitialFormat::kLammps);
  EXPECT_EQ(sc.params.density, 7800.0);
  const auto s = mgcd::io::make_initial_state(sc);
  EXPECT_EQ(s.position.size(), 3u);
  EXPECT_EQ(s.box.height, 2.1);
  // The file's bytes are part of the hash.
  mgcd::test::write_file(dir / "data" / "data.M", replace(kLammps, "0.4 0.9 1.0", "0.4 0.9 1.01"));
  EXPECT_NE(mgcd::io::load_scenario(dir / "peer.toml").physics_hash, sc.physics_hash);
  // Different densities cannot run in one dem simulation.
  mgcd::test::write_file(dir / "data" / "data.M", replace(kLammps, "0.01 7800.0", "0.01 2500.0"));
  try {
    (void)mgcd::io::load_scenario(dir / "peer.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "one density");
  }
  // The box comes from the file.
  mgcd::test::write_file(dir / "boxed.toml", "[initial]\nfile = \"data/data.M\"\n[box]\naspect = 3\n");
  try {
    (void)mgcd::io::load_scenario(dir / "boxed.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "the box comes from the LAMMPS data file");
  }
}

TEST(InitialFiles, ScenarioWithCsvFileAndMissingFile) {
  mgcd::test::ScratchDir dir;
  mgcd::test::write_file(dir / "init.csv", "x,y,z,r\n0.1,0.2,0.3,0.05\n0.6,0.7,0.3,0.05\n");
  mgcd::test::write_file(dir / "csv.toml",
                         "[initial]\nfile = \"init.csv\"\ndensity = 2500\n[box]\nlx = 1\nly = 1\nheight = 1\n");
  const mgcd::io::Scenario sc = mgcd::io::load_scenario(dir / "csv.toml");
  EXPECT_EQ(sc.params.density, 2500.0);
  const auto s = mgcd::io::make_initial_state(sc);
  EXPECT_EQ(s.box.lx, 1.0);
  EXPECT_EQ(s.position[1], Vec3d(0.6, 0.7, 0.3));
  mgcd::test::write_file(dir / "gone.toml", "[initial]\nfile = \"nothere.csv\"\n");
  try {
    (void)mgcd::io::load_scenario(dir / "gone.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "nothere.csv");
    // Found by fuzzing (tests/fuzz/fuzz_scenario.cpp): the message named only the missing
    // file, not the scenario, line and key that name it.
    EXPECT_HAS(e.what(), "gone.toml' line 2, column 8: initial.file: '");
    EXPECT_HAS(e.what(), "nothere.csv' does not exist");
  }
  mgcd::test::write_file(dir / "dir.toml", "[initial]\nfile = \".\"\n");
  try {
    (void)mgcd::io::load_scenario(dir / "dir.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "dir.toml' line 2, column 8: initial.file:");
    EXPECT_HAS(e.what(), "is a directory");
  }
}

TEST(ShippedScenarios, ParseAndSayWhatTheirCommentsSay) {
  const fs::path dir = MGCD_SCENARIO_DIR;
  const mgcd::io::Scenario def = mgcd::io::load_scenario(dir / "default.toml");
  EXPECT_GT(def.output.frame_interval, 0u);
  const auto def_state = mgcd::io::make_initial_state(def);
  EXPECT_GE(def_state.position.size(), 2000u);
  EXPECT_LE(def_state.position.size(), 10000u);

  const mgcd::io::Scenario mono = mgcd::io::load_scenario(dir / "paper_monosize.toml");
  ASSERT_EQ(mono.species.size(), 1u);
  EXPECT_EQ(*mono.species[0].count, 10000u);
  EXPECT_EQ(mono.species[0].radius, 0.05);
  EXPECT_EQ(mono.params.mu_pp, 0.0);
  EXPECT_EQ(mono.params.growing_steps, 20000u);
  EXPECT_EQ(mono.params.total_steps, 300000u);
  EXPECT_EQ(mono.params.dt, 1e-5);
  EXPECT_EQ(mono.measure.below_top, 0.3);
  EXPECT_FALSE(mono.box.explicit_size);

  const mgcd::io::Scenario bin = mgcd::io::load_scenario(dir / "paper_binary.toml");
  const auto s = mgcd::io::make_initial_state(bin);
  EXPECT_EQ(std::count(s.species.begin(), s.species.end(), 0u), 200);
  EXPECT_EQ(std::count(s.species.begin(), s.species.end(), 1u), 60000);
  EXPECT_EQ(bin.params.mu_pp, 0.0);
}

}  // namespace
