// Scenario files: defaults, every kind of bad key (named with file, key and line), the physics
// hash, and the particles a scenario makes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "mgcd/dem/params.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/scenario.hpp"
#include "scratch_dir.hpp"

namespace {

using mgcd::io::Error;
using mgcd::io::Scenario;

constexpr const char* kMinimal = R"(
[[species]]
radius = 0.05
count = 100
)";

Scenario parse(const std::string& text) {
  return mgcd::io::parse_scenario(text, "bed.toml", std::filesystem::path("."));
}

// What parsing says, or "" when the text parsed.
std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

double ball(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

TEST(Scenario, MinimalTakesTheDocumentedDefaults) {
  const Scenario sc = parse(kMinimal);
  const mgcd::dem::DemParams d;
  EXPECT_EQ(sc.seed, 1u);
  EXPECT_EQ(sc.threads, 0);
  EXPECT_FALSE(sc.box.explicit_size);
  EXPECT_EQ(sc.box.volume_factor, 2.0);
  EXPECT_EQ(sc.box.aspect, 2.0);
  ASSERT_EQ(sc.species.size(), 1u);
  EXPECT_EQ(sc.species[0].name, "species0");
  EXPECT_EQ(sc.species[0].density, 7800.0);
  EXPECT_EQ(sc.params.k_n, 1.0e7);
  EXPECT_EQ(sc.params.k_s, 1.0e7);
  EXPECT_EQ(sc.params.damping, mgcd::dem::DampingModel::kHysteretic);
  EXPECT_EQ(sc.params.gamma_n, 0.7);
  EXPECT_EQ(sc.params.mu_pp, 0.0);
  EXPECT_EQ(sc.params.mu_wall, 0.5);
  EXPECT_EQ(sc.params.dt, 1.0e-5);
  EXPECT_EQ(sc.params.growing_steps, 20000u);
  EXPECT_EQ(sc.params.total_steps, 300000u);
  EXPECT_EQ(sc.params.skin, d.skin);
  EXPECT_EQ(sc.params.gravity, 9.8);
  EXPECT_EQ(sc.params.density, 7800.0);
  EXPECT_EQ(sc.params.settled_ke_per_particle, 0.0);
  EXPECT_EQ(sc.measure.below_top, 0.3);
  EXPECT_EQ(sc.output.folder, "runs/bed");
  EXPECT_EQ(sc.output.frame_interval, 10000u);
  EXPECT_EQ(sc.output.checkpoint_interval, 50000u);
  EXPECT_FALSE(sc.output.contacts);
  EXPECT_EQ(mgcd::dem::validate(sc.params), "");
}

TEST(Scenario, EveryKeyIsRead) {
  const Scenario sc = parse(R"(
seed = 42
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
name = "small"
distribution = "uniform"
radius_min = 0.01
radius_max = 0.02
volume_fraction = 0.25
density = 2500.0
[material]
k_n = 2e6
k_s = 1e6
damping = "dashpot"
restitution = 0.5
mu_pp = 0.1
mu_wall = 0.3
[run]
dt = 2e-6
growing_steps = 1_000
total_steps = 5000
settled_ke_per_particle = 1e-6
settle_min_steps = 10
skin = 0.002
gravity = 1.6
max_speed = 20
max_overlap_ratio = 0.1
[measure]
below_top = 0.1
profile_dz = 0.01
[output]
folder = "somewhere/else"
frame_interval = 100
contacts = true
checkpoint_interval = 0
progress_interval = 0.5
)");
  EXPECT_EQ(sc.seed, 42u);
  EXPECT_EQ(sc.threads, 3);
  EXPECT_EQ(sc.box.volume_factor, 2.5);
  EXPECT_EQ(sc.box.aspect, 1.5);
  ASSERT_EQ(sc.species.size(), 2u);
  EXPECT_EQ(sc.species[1].name, "small");
  EXPECT_EQ(sc.species[1].distribution, mgcd::io::RadiusDistribution::kUniform);
  EXPECT_EQ(*sc.species[1].volume_fraction, 0.25);
  EXPECT_EQ(sc.params.density, 2500.0);
  EXPECT_EQ(sc.params.k_n, 2e6);
  EXPECT_EQ(sc.params.k_s, 1e6);
  EXPECT_EQ(sc.params.damping, mgcd::dem::DampingModel::kLinearDashpot);
  EXPECT_EQ(sc.params.restitution, 0.5);
  EXPECT_EQ(sc.params.mu_pp, 0.1);
  EXPECT_EQ(sc.params.mu_wall, 0.3);
  EXPECT_EQ(sc.params.dt, 2e-6);
  EXPECT_EQ(sc.params.growing_steps, 1000u);
  EXPECT_EQ(sc.params.total_steps, 5000u);
  EXPECT_EQ(sc.params.settled_ke_per_particle, 1e-6);
  EXPECT_EQ(sc.params.settle_min_steps, 10u);
  EXPECT_EQ(sc.params.skin, 0.002);
  EXPECT_EQ(sc.params.gravity, 1.6);
  EXPECT_EQ(sc.params.max_speed, 20.0);
  EXPECT_EQ(sc.params.max_overlap_ratio, 0.1);
  EXPECT_EQ(sc.measure.below_top, 0.1);
  EXPECT_EQ(sc.measure.profile_dz, 0.01);
  EXPECT_EQ(sc.output.folder, "somewhere/else");
  EXPECT_EQ(sc.output.frame_interval, 100u);
  EXPECT_TRUE(sc.output.contacts);
  EXPECT_EQ(sc.output.checkpoint_interval, 0u);
  EXPECT_EQ(sc.output.progress_interval, 0.5);
}

TEST(ScenarioErrors, UnknownKeyNamesFileKeyAndLine) {
  const std::string e = error_of("[[species]]\nradius = 0.05\ncount = 10\n[material]\nk_n = 1e7\nk_m = 3\n");
  EXPECT_HAS(e, "'bed.toml'");
  EXPECT_HAS(e, "line 6");
  EXPECT_HAS(e, "material.k_m");
  EXPECT_HAS(e, "unknown key");
  EXPECT_HAS(e, "k_n");  // the known keys are listed
}

TEST(ScenarioErrors, UnknownSectionAndTopLevelKey) {
  EXPECT_HAS(error_of(std::string(kMinimal) + "[mateiral]\nk_n = 1\n"), "mateiral: unknown key");
  const std::string e = error_of("sead = 3\n" + std::string(kMinimal));
  EXPECT_HAS(e, "line 1");
  EXPECT_HAS(e, "sead: unknown key");
}

TEST(ScenarioErrors, UnknownKeyInSpeciesNamesTheTable) {
  const std::string e = error_of("[[species]]\nradius = 0.05\ncount = 10\n[[species]]\nradius = 0.01\ncuont = 5\n");
  EXPECT_HAS(e, "line 6");
  EXPECT_HAS(e, "species[1].cuont: unknown key");
}

TEST(ScenarioErrors, WrongTypes) {
  const std::string e = error_of(std::string(kMinimal) + "[material]\nk_n = \"stiff\"\n");
  EXPECT_HAS(e, "'bed.toml' line 6, column 7");
  EXPECT_HAS(e, "material.k_n: expected a number (N/m), found a string");
  const std::string steps = error_of(std::string(kMinimal) + "[run]\ntotal_steps = 3e5\n");
  EXPECT_HAS(steps, "run.total_steps: expected an integer");
  EXPECT_HAS(steps, "300_000");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[output]\ncontacts = 1\n"),
             "output.contacts: expected a boolean");
  EXPECT_HAS(error_of("material = 3\n" + std::string(kMinimal)), "material: expected a table");
  EXPECT_HAS(error_of("[species]\nradius = 0.05\ncount = 10\n"),
             "species: expected an array of tables ([[species]])");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[output]\nfolder = 7\n"),
             "output.folder: expected a string");
}

TEST(ScenarioErrors, OutOfRange) {
  const std::string e = error_of(std::string(kMinimal) + "[run]\ndt = -1e-5\n");
  EXPECT_HAS(e, "line 6");
  EXPECT_HAS(e, "run.dt = -1e-05: must be > 0 (s)");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[material]\ngamma_n = 1.0\n"),
             "material.gamma_n = 1: must be in [0, 1)");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[material]\nmu_pp = -0.1\n"), "material.mu_pp");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[run]\ngrowing_steps = -5\n"),
             "run.growing_steps = -5: must be >= 0");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[box]\nvolume_factor = 1.0\n"),
             "box.volume_factor = 1: must be > 1");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[run]\ndt = inf\n"), "run.dt = inf");
  EXPECT_HAS(error_of("[[species]]\nradius = 0\ncount = 10\n"), "species[0].radius = 0: must be > 0 (m)");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[run]\ngrowing_steps = 10\ntotal_steps = 5\n"),
             "total_steps = 5 must be >= growing_steps = 10");
}

// Found by the scenario fuzzer: a lognormal median whose bounds, made from it, lie outside what
// the bound keys accept parsed, and the scenario written back (with the bounds as keys) did not;
// and a value past 1e308 was refused as "must be > 0", a condition it met.
TEST(ScenarioErrors, BoundsMadeFromTheMedianAreOnesTheKeysAccept) {
  EXPECT_HAS(error_of("[[species]]\ndistribution = \"lognormal\"\nradius = 1e308\nsigma = 0.1\n"
                      "count = 5\n"),
             "species[0].radius: gives radius_max = radius exp(3 sigma) = 1.3498588075760033e+308, "
             "above 1e308: give radius_max (m)");
  EXPECT_HAS(error_of("[[species]]\ndistribution = \"lognormal\"\nradius = 5e-324\nsigma = 0.5\n"
                      "count = 5\n"),
             "species[0].radius: gives radius_min = radius exp(-3 sigma) = 0, not > 0");
  // With the bound given, a median whose exp(3 sigma) bound is above 1e308 parses.
  EXPECT_HAS(error_of("[[species]]\ndistribution = \"lognormal\"\nradius = 9e307\nsigma = 0.2\n"
                      "count = 5\n"),
             "give radius_max (m)");
  EXPECT_EQ(error_of("[[species]]\ndistribution = \"lognormal\"\nradius = 9e307\nsigma = 0.2\n"
                     "radius_max = 1e308\ncount = 5\n"),
            "");
  EXPECT_HAS(error_of("[[species]]\nradius = 1.5e308\ncount = 5\n"),
             "species[0].radius = 1.5e+308: must be > 0 and at most 1e308 in magnitude (m)");
  // A uniform species' mean radius of two bounds near the top does not overflow.
  const Scenario sc = parse(
      "[[species]]\ndistribution = \"uniform\"\nradius_min = 9e307\nradius_max = 1e308\n"
      "count = 5\n");
  EXPECT_EQ(sc.species[0].radius, 9.5e307);
}

TEST(ScenarioErrors, BadCombinations) {
  EXPECT_HAS(error_of("[[species]]\nradius = 0.05\n"),
             "species[0]: count (particles) or volume_fraction (1) is required");
  EXPECT_HAS(error_of("[[species]]\ncount = 5\n"), "species[0]: radius (m) is required");
  EXPECT_HAS(error_of("[[species]]\nradius = 0.05\ncount = 5\nvolume_fraction = 0.5\n"),
             "either count or volume_fraction");
  EXPECT_HAS(error_of("[[species]]\ndistribution = \"gaussian\"\nradius = 0.05\ncount = 5\n"),
             "species[0].distribution: \"gaussian\" is not one of");
  EXPECT_HAS(error_of("[[species]]\ndistribution = \"uniform\"\nradius_min = 0.02\nradius_max = 0.01\ncount = 5\n"),
             "species[0].radius_max: must be > radius_min");
  EXPECT_HAS(error_of("[[species]]\nradius = 0.05\nradius_min = 0.01\ncount = 5\n"),
             "species[0].radius_min: has no effect with distribution = \"fixed\"");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[material]\ngamma_n = 0.5\ndamping = \"dashpot\"\n"),
             "material.gamma_n: applies to damping = \"hysteretic\"");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[material]\nrestitution = 0.5\n"),
             "material.restitution: applies to damping = \"dashpot\"");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[box]\nlx = 1.0\n"),
             "explicit box sizes need all three");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[box]\nlx = 1\nly = 1\nheight = 2\nvolume_factor = 3\n"),
             "box.volume_factor: has no effect");
  EXPECT_HAS(error_of("[[species]]\nradius = 0.05\nvolume_fraction = 1.0\n"),
             "explicit box");
  EXPECT_HAS(error_of("[[species]]\nradius = 0.05\ncount = 10\n[[species]]\nradius = 0.01\nvolume_fraction = 1.0\n"),
             "must sum to less than 1");
  EXPECT_HAS(error_of("[[species]]\nradius = 0.05\ncount = 10\n[[species]]\nradius = 0.01\ncount = 10\ndensity = 2500\n"),
             "species[1].density: = 2500 differs from species[0].density = 7800");
  EXPECT_HAS(error_of(""), "no particles");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[initial]\nfile = \"x.csv\"\n"),
             "either from [[species]] tables or from an [initial] file");
  EXPECT_HAS(error_of(std::string(kMinimal) + "[output]\nfolder = \"\"\n"),
             "output.folder: must not be empty");
}

TEST(Scenario, TheCreepRule) {
  const Scenario off = parse(kMinimal);
  EXPECT_FALSE(off.creep.on());
  EXPECT_EQ(off.creep.window, 0.2);
  const Scenario on = parse(std::string(kMinimal) +
                            "[run]\ncreep_phi_change = 0.001\ncreep_window = 0.25\n"
                            "creep_ke_per_particle = 1e-6\n");
  EXPECT_TRUE(on.creep.on());
  EXPECT_EQ(on.creep.phi_change, 0.001);
  EXPECT_EQ(on.creep.window, 0.25);
  EXPECT_EQ(on.creep.ke_per_particle, 1e-6);
  // It only decides when a run ends: a run can be extended under another rule.
  EXPECT_EQ(on.physics_hash, off.physics_hash);
  // Written out and read back, the rule is the same.
  const Scenario again = parse(mgcd::io::format_scenario(on));
  EXPECT_EQ(again.creep.phi_change, 0.001);
  EXPECT_EQ(again.creep.window, 0.25);
  EXPECT_EQ(again.creep.ke_per_particle, 1e-6);
  EXPECT_FALSE(parse(mgcd::io::format_scenario(off)).creep.on());
}

TEST(ScenarioErrors, TheCreepRulesKeys) {
  const std::string m(kMinimal);
  EXPECT_HAS(error_of(m + "[run]\ncreep_phi_change = -0.1\n"),
             "run.creep_phi_change = -0.1: must be in [0, 1)");
  EXPECT_HAS(error_of(m + "[run]\ncreep_phi_change = 0.001\ncreep_window = 0\n"),
             "run.creep_window = 0: must be in (0, 1]");
  EXPECT_HAS(error_of(m + "[run]\ncreep_window = 0.3\n"),
             "run.creep_window: applies with creep_phi_change > 0");
  EXPECT_HAS(error_of(m + "[run]\ncreep_ke_per_particle = 1e-6\n"),
             "run.creep_ke_per_particle: applies with creep_phi_change > 0");
  EXPECT_HAS(error_of(m + "[run]\ncreep_phi_change = 0.001\n[output]\nhistory_interval = 0\n"),
             "run.creep_phi_change: the creep rule is judged on history.csv's rows");
}

TEST(ScenarioErrors, NotToml) {
  const std::string e = error_of("[[species]]\nradius = 0.05\ncount = = 3\n");
  EXPECT_HAS(e, "'bed.toml' line 3");
  EXPECT_HAS(e, "not valid TOML");
}

TEST(ScenarioErrors, MissingFileIsNamed) {
  mgcd::test::ScratchDir dir;
  try {
    (void)mgcd::io::load_scenario(dir / "absent.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "absent.toml");
  }
}

TEST(ScenarioHash, NormalisedContentOnly) {
  const Scenario a = parse(kMinimal);
  // Same physics written differently (comments, defaults spelled out, another float spelling,
  // key order, output and measure settings, threads): same hash.
  const Scenario b = parse(R"(# a comment
threads = 2
[[species]]
count = 100   # spheres
radius = 5e-2
density = 7800
[material]
k_n = 10_000_000
[output]
frame_interval = 7
folder = "x"
[measure]
below_top = 0.2
)");
  EXPECT_EQ(a.physics_hash, b.physics_hash);
  EXPECT_EQ(a.canonical, b.canonical);
  EXPECT_NE(a.physics_hash, parse(std::string(kMinimal) + "[material]\nk_n = 2e7\n").physics_hash);
  EXPECT_NE(a.physics_hash, parse("seed = 2\n" + std::string(kMinimal)).physics_hash);
  // The keys that only decide when a run ends are not in it (a run can be extended) ...
  EXPECT_EQ(a.physics_hash, parse(std::string(kMinimal) + "[run]\ntotal_steps = 30000\n").physics_hash);
  EXPECT_EQ(a.physics_hash,
            parse(std::string(kMinimal) +
                  "[run]\nsettled_ke_per_particle = 1e-3\nsettle_min_steps = 7\nmax_speed = 50\n"
                  "max_overlap_ratio = 0.1\n")
                .physics_hash);
  // ... while those of the step are; and the legacy (format 1) hash still has them all.
  EXPECT_NE(a.physics_hash, parse(std::string(kMinimal) + "[run]\ndt = 2e-5\n").physics_hash);
  EXPECT_NE(a.physics_hash, parse(std::string(kMinimal) + "[run]\nskin = 0.004\n").physics_hash);
  EXPECT_NE(a.legacy_hash, parse(std::string(kMinimal) + "[run]\ntotal_steps = 30000\n").legacy_hash);
  EXPECT_EQ(mgcd::io::hash_hex(a.physics_hash).size(), 18u);
  // Stable across builds and platforms: the canonical text is fixed, and so is FNV-1a.
  EXPECT_EQ(mgcd::io::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
}

TEST(ScenarioParticles, PaperBoxAndSeededPlacement) {
  const Scenario sc = parse(kMinimal);
  const mgcd::dem::InitialState s = mgcd::io::make_initial_state(sc);
  ASSERT_EQ(s.position.size(), 100u);
  const double vol = 100 * ball(0.05);
  EXPECT_NEAR(s.box.lx * s.box.ly * s.box.height, 2.0 * vol, 1e-12);
  EXPECT_NEAR(s.box.height, 2.0 * s.box.lx, 1e-12);
  EXPECT_EQ(s.box.lx, s.box.ly);
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    EXPECT_GE(s.position[i].x(), 0.0);
    EXPECT_LT(s.position[i].x(), s.box.lx);
    EXPECT_GE(s.position[i].z(), 0.05);
    EXPECT_LE(s.position[i].z(), s.box.height - 0.05);
  }
  const mgcd::dem::InitialState again = mgcd::io::make_initial_state(sc);
  EXPECT_EQ(again.position, s.position);
  const mgcd::dem::InitialState other = mgcd::io::make_initial_state(parse("seed = 9\n" + std::string(kMinimal)));
  EXPECT_NE(other.position, s.position);
}

TEST(ScenarioParticles, VolumeFractionSetsTheCount) {
  // The peers' case B: 200 big, and small spheres as 3/13 of the particles' volume.
  const Scenario sc = parse(R"(
[[species]]
radius = 0.05
count = 200
[[species]]
radius = 0.005
volume_fraction = 0.23076923076923078
)");
  const mgcd::dem::InitialState s = mgcd::io::make_initial_state(sc);
  ASSERT_EQ(s.radius.size(), 60200u);
  EXPECT_EQ(std::count(s.species.begin(), s.species.end(), 1u), 60000);
  EXPECT_EQ(s.species.front(), 0u);
  EXPECT_EQ(s.radius.back(), 0.005);
}

TEST(ScenarioParticles, ExplicitBoxWithFractionsOnly) {
  const Scenario sc = parse(R"(
[box]
lx = 1.0
ly = 0.5
height = 2.0
volume_factor = 4.0
[[species]]
radius = 0.05
volume_fraction = 1.0
)");
  const mgcd::dem::InitialState s = mgcd::io::make_initial_state(sc);
  EXPECT_EQ(s.box.lx, 1.0);
  EXPECT_EQ(s.box.ly, 0.5);
  EXPECT_EQ(s.box.height, 2.0);
  // 1 m^3 / 4 of spheres of 5.236e-4 m^3: 477.46 -> 477.
  EXPECT_EQ(s.radius.size(), 477u);
}

TEST(ScenarioParticles, Distributions) {
  const Scenario sc = parse(R"(
[[species]]
distribution = "uniform"
radius_min = 0.02
radius_max = 0.04
count = 2000
[[species]]
distribution = "lognormal"
radius = 0.03
sigma = 0.2
radius_max = 0.04
count = 2000
)");
  const mgcd::dem::InitialState s = mgcd::io::make_initial_state(sc);
  ASSERT_EQ(s.radius.size(), 4000u);
  double mean_u = 0.0, lo_l = 1.0, hi_l = 0.0;
  for (std::size_t i = 0; i < 2000; ++i) {
    EXPECT_GE(s.radius[i], 0.02);
    EXPECT_LE(s.radius[i], 0.04);
    mean_u += s.radius[i] / 2000.0;
  }
  for (std::size_t i = 2000; i < 4000; ++i) {
    lo_l = std::min(lo_l, s.radius[i]);
    hi_l = std::max(hi_l, s.radius[i]);
  }
  EXPECT_NEAR(mean_u, 0.03, 0.0005);
  EXPECT_GE(lo_l, 0.03 * std::exp(-0.6));
  EXPECT_LE(hi_l, 0.04);
  EXPECT_LT(lo_l, 0.022);  // the lower tail is drawn (median e^(-1.5 sigma) = 0.0222)
}

TEST(ScenarioParticles, InitialStateTooSmallForTheBoxIsNamed) {
  const Scenario sc = parse("[box]\nlx = 0.1\nly = 1\nheight = 1\n[[species]]\nradius = 0.05\ncount = 2\n");
  try {
    (void)mgcd::io::make_initial_state(sc);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "'bed.toml'");
    EXPECT_HAS(e.what(), "must exceed");
  }
}

}  // namespace
