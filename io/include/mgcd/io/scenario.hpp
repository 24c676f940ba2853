#pragma once
/// A packing scenario: the TOML file mgcd-pack runs (README "Scenario files" lists every key with
/// its unit and default). Parsing checks everything once, up front: an unknown key, a value of
/// the wrong type or out of range, a missing required key or a combination that makes no sense
/// is an Error whose message names the file, the line (and column) and the key, e.g.
///   "bed.toml:7:1: material.k_m: unknown key (known: k_n, k_s, damping, ...)"
/// so that a run never starts on a bad scenario.
///
/// Sections: top-level `seed`, `threads`; [box], [[species]], [material], [run], [measure],
/// [output], [initial]. The parsed form maps onto dem::DemParams (params) and, through
/// make_initial_state(), onto dem::InitialState.
///
/// Hash: physics_hash is FNV-1a 64 of a canonical text of everything that determines the
/// trajectory (box, species, material, the run's dt, growing steps, skin and gravity, seed, and
/// the bytes of the initial-state file), with numbers written as their shortest round-trip text.
/// Output, measure and thread settings are left out, and so are the keys that only decide when a
/// run ends (run.total_steps, run.settled_ke_per_particle, run.settle_min_steps, run.max_speed,
/// run.max_overlap_ratio, run.creep_*): a run resumed with another thread count, frame interval or output
/// folder, or extended with more steps, keeps its hash; a checkpoint is only resumed under a
/// scenario with the same hash (check_resume_hash).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/params.hpp"

namespace mgcd::io {

/// [box]: the paper's rule (volume_factor x the particles' volume, height = aspect x side), or
/// explicit sizes (lx, ly, height all given).
struct BoxSpec {
  bool explicit_size = false;
  double volume_factor = 2.0;  ///< (1) box volume / particle volume, > 1.
  double aspect = 2.0;         ///< (1) height / side, > 0.
  double lx = 0.0;             ///< (m) explicit sizes only.
  double ly = 0.0;             ///< (m)
  double height = 0.0;         ///< (m)
};

enum class RadiusDistribution : std::uint8_t {
  kFixed,      ///< Every particle has `radius`.
  kUniform,    ///< Uniform in [radius_min, radius_max].
  kLognormal,  ///< ln R normal around ln(radius) with sigma, truncated to [radius_min, radius_max].
};

/// One [[species]] table.
struct SpeciesSpec {
  std::string name;
  RadiusDistribution distribution = RadiusDistribution::kFixed;
  double radius = 0.0;      ///< (m) fixed radius, or the lognormal median.
  double radius_min = 0.0;  ///< (m) uniform / lognormal bounds.
  double radius_max = 0.0;  ///< (m)
  double sigma = 0.0;       ///< (1) lognormal: standard deviation of ln R.
  std::optional<std::uint64_t> count;    ///< Particles of this species, or
  std::optional<double> volume_fraction; ///< its share of the particles' volume.
  double density = 7800.0;               ///< (kg/m^3)
  std::size_t line = 0;                  ///< Where the table starts (messages).
};

enum class InitialFormat : std::uint8_t { kCsv, kLammps };

/// [initial]: the particles come from a file instead of [[species]].
struct InitialSpec {
  std::filesystem::path file;  ///< Resolved against the scenario's folder.
  InitialFormat format = InitialFormat::kCsv;
  double density = 7800.0;     ///< (kg/m^3) CSV only (a LAMMPS file has its own column).
  /// The file's particles (and a LAMMPS file's box) as parse_scenario read them; the run's
  /// state is made from them by make_initial_state.
  dem::InitialState loaded;
};

/// [measure]: Eq. 17 and the phi(z) profile of the summary.
struct MeasureSpec {
  double below_top = 0.3;   ///< (m) calculation plane below the highest particle top.
  double profile_dz = 0.0;  ///< (m) profile bin height; 0: the largest target radius.
};

/// [run]'s creep rule: the run ends as settled once the bed has stopped creeping. It is judged
/// at history.csv's rows (so it needs output.history_interval > 0): at a settling row of step s,
/// at least settle_min_steps after the growing stage, the rows of the window [s (1 - window), s]
/// -- all of them in the settling stage, at least three, the first at most one history interval
/// after the window's start -- have packing densities within `phi_change` of each other (max -
/// min), and, when ke_per_particle > 0, the row's translational kinetic energy per particle is
/// below it (a frictionless sphere's spin is never damped, so the rotational part is left out). The
/// apps read it; dem never sees it. Off while phi_change is 0.
struct CreepRule {
  double phi_change = 0.0;       ///< (1) run.creep_phi_change; 0: off.
  double window = 0.2;           ///< (1) run.creep_window, in (0, 1]: a share of the steps so far.
  double ke_per_particle = 0.0;  ///< (J) run.creep_ke_per_particle (translational); 0: none.
  [[nodiscard]] bool on() const noexcept { return phi_change > 0.0; }
};

/// [output].
struct OutputSpec {
  std::string folder;                          ///< As written (or "runs/<scenario stem>").
  std::uint64_t frame_interval = 10000;        ///< (steps) 0: only the final frame.
  bool contacts = false;                       ///< Contact network in the frames.
  std::uint64_t checkpoint_interval = 50000;   ///< (steps) 0: only at the end / on a signal.
  double progress_interval = 5.0;              ///< (s, wall clock) 0: no progress lines.
  std::uint64_t history_interval = 1000;       ///< (steps) history.csv rows; 0: none.
};

struct Scenario {
  std::filesystem::path source;   ///< The file (as given to load_scenario).
  std::uint64_t seed = 1;
  int threads = 0;                ///< 0: not set (all cores, unless --threads / MGCD_THREADS).
  BoxSpec box;
  std::vector<SpeciesSpec> species;
  std::optional<InitialSpec> initial;
  dem::DemParams params;
  CreepRule creep;
  MeasureSpec measure;
  OutputSpec output;
  std::string canonical;          ///< The normalised physics text the hash is taken of.
  std::uint64_t physics_hash = 0;
  /// The hash of the format-1 text, which also covered the run-control keys: checkpoints
  /// written before run extension carry it.
  std::uint64_t legacy_hash = 0;
};

/// Parses scenario text. `source` names it in messages; relative [initial] paths are resolved
/// against `base_dir`. Throws Error. The hash includes the initial file's bytes (read here).
[[nodiscard]] Scenario parse_scenario(std::string_view text, std::string_view source,
                                      const std::filesystem::path& base_dir);
/// Reads and parses a scenario file; throws Error naming the file (missing, unreadable, bad).
[[nodiscard]] Scenario load_scenario(const std::filesystem::path& path);

/// The scenario as TOML with every key written out (defaults filled in, the [initial] file as an
/// absolute path, numbers as their shortest round-trip text): parsing it gives the same scenario
/// and the same physics_hash.
[[nodiscard]] std::string format_scenario(const Scenario& scenario);

/// The particles the run starts from, made here and only here: radii drawn per species
/// (seeded), centres uniform in the box (x, y in [0, L), z in [R, H - R]), zero velocities; or
/// the [initial] file's particles, in the box the file (LAMMPS) or [box] (CSV) gives. Checks the
/// result with dem's validate (box side vs. radii and skin) and throws Error naming the file.
/// (The density is the scenario's params.density, set once by parse_scenario.)
[[nodiscard]] dem::InitialState make_initial_state(const Scenario& scenario);

/// "0x" and 16 hex digits.
[[nodiscard]] std::string hash_hex(std::uint64_t hash);

/// Throws Error (naming both files and what may differ) unless a checkpoint with this scenario
/// hash may be resumed under `scenario`: its physics hash, or for a checkpoint written before
/// run extension the legacy hash of the same [run] table.
void check_resume_hash(std::uint64_t checkpoint_hash, const Scenario& scenario,
                       const std::filesystem::path& checkpoint);

/// FNV-1a 64 of bytes (the hash the scenario uses), continuing from `h`.
[[nodiscard]] std::uint64_t fnv1a64(std::string_view bytes,
                                    std::uint64_t h = 0xcbf29ce484222325ull) noexcept;

}  // namespace mgcd::io
