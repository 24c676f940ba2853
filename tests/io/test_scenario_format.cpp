// format_scenario: a parsed scenario written back as TOML parses to the same scenario (the same
// canonical physics text and hash, the same output and measure settings), and writing that
// again gives the same text. The fuzz target tests/fuzz/fuzz_scenario.cpp checks the same on
// every input it parses; these are the cases a reader can see.
#include <gtest/gtest.h>

#include <string>

#include "mgcd/io/scenario.hpp"
#include "scratch_dir.hpp"

namespace {

using mgcd::io::Scenario;

Scenario parse(const std::string& text, const std::filesystem::path& base = ".") {
  return mgcd::io::parse_scenario(text, "bed.toml", base);
}

void expect_round_trip(const std::string& text, const std::filesystem::path& base = ".") {
  SCOPED_TRACE(text);
  const Scenario a = parse(text, base);
  const std::string written = mgcd::io::format_scenario(a);
  const Scenario b = parse(written, base);
  EXPECT_EQ(b.canonical, a.canonical) << written;
  EXPECT_EQ(b.physics_hash, a.physics_hash);
  EXPECT_EQ(b.threads, a.threads);
  EXPECT_EQ(b.output.folder, a.output.folder);
  EXPECT_EQ(b.output.contacts, a.output.contacts);
  EXPECT_EQ(b.output.progress_interval, a.output.progress_interval);
  EXPECT_EQ(b.measure.below_top, a.measure.below_top);
  ASSERT_EQ(b.species.size(), a.species.size());
  for (std::size_t k = 0; k < a.species.size(); ++k)
    EXPECT_EQ(b.species[k].name, a.species[k].name);
  EXPECT_EQ(mgcd::io::format_scenario(b), written);
}

TEST(ScenarioFormat, EveryKindOfScenarioRoundTrips) {
  expect_round_trip("[[species]]\nradius = 0.05\ncount = 100\n");
  expect_round_trip(R"(seed = 42
threads = 3
[box]
volume_factor = 2.5
aspect = 1.5
[[species]]
name = "big"
radius = 0.05
count = 10
density = 2500
[[species]]
distribution = "uniform"
radius_min = 0.01
radius_max = 0.02
volume_fraction = 0.25
density = 2500.0
[[species]]
distribution = "lognormal"
radius = 0.03
sigma = 0.1
count = 7
density = 2500
[material]
damping = "dashpot"
restitution = 0.5
[run]
dt = 2e-6
growing_steps = 1_000
total_steps = 5000
[measure]
profile_dz = 0.01
[output]
folder = "some where/else"
contacts = true
progress_interval = 0.5
)");
  // Explicit box, species by count (volume_factor must then stay unwritten) and by fractions.
  expect_round_trip(
      "[box]\nlx = 1\nly = 0.5\nheight = 2.0\n[[species]]\nradius = 0.05\ncount = 9\n");
  expect_round_trip(
      "[box]\nlx = 1.0\nly = 0.5\nheight = 2.0\nvolume_factor = 4.0\n[[species]]\nradius = "
      "0.05\nvolume_fraction = 1.0\n");
  // Numbers that read as integers, tiny and huge ones; names that need escapes.
  expect_round_trip(
      "seed = 18446744073709551\n[[species]]\nname = \"a \\\"q\\\" \\\\ \\t\\u00e9\"\nradius = "
      "3\ncount = 1\n[run]\ndt = 5e-324\ngravity = 1e300\n");
}

TEST(ScenarioFormat, InitialFilesAreWrittenAsAbsolutePaths) {
  mgcd::test::ScratchDir dir;
  mgcd::test::write_file(dir / "init.csv", "x,y,z,r\n0.1,0.2,0.3,0.05\n0.6,0.7,0.3,0.05\n");
  expect_round_trip("[initial]\nfile = \"init.csv\"\ndensity = 2500\n", dir.path());
  const Scenario a = parse("[initial]\nfile = \"init.csv\"\n", dir.path());
  const std::string written = mgcd::io::format_scenario(a);
  EXPECT_NE(written.find(std::filesystem::absolute(dir / "init.csv").string()), std::string::npos)
      << written;
  // The text stands on its own: parsed against another folder, it names the same file.
  EXPECT_EQ(parse(written, "/").physics_hash, a.physics_hash);
}

}  // namespace
