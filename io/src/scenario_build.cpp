// From a parsed scenario to the particles a run starts from, and the physics hash.
#include "scenario_build.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "csv_rows.hpp"
#include "file_read.hpp"
#include "mgcd/core/workloads.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/initial_files.hpp"
#include "mgcd/io/scenario.hpp"

namespace mgcd::io {

namespace {

// Radii are drawn from their own stream, so that adding a species with fixed radii does not
// move the others' positions (positions use the seed itself, as dem::make_growing_state).
constexpr std::uint64_t kRadiusStream = 0x5851F42D4C957F2Dull;
// A generated scenario larger than this is almost surely a unit mistake (mm for m); refuse it
// rather than allocate for minutes.
constexpr std::uint64_t kMaxGenerated = 200'000'000ull;

double ball_volume(double r) { return (4.0 / 3.0) * std::numbers::pi * r * r * r; }

double draw_radius(const SpeciesSpec& sp, workloads::Rng& rng) {
  switch (sp.distribution) {
    case RadiusDistribution::kFixed:
      return sp.radius;
    case RadiusDistribution::kUniform:
      return rng.uniform(sp.radius_min, sp.radius_max);
    case RadiusDistribution::kLognormal:
      for (;;) {  // Box-Muller, truncated by rejection (the bounds are >= e^(-3 sigma) wide).
        const double u1 = 1.0 - rng.uniform();  // (0, 1]
        const double u2 = rng.uniform();
        const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
        const double r = sp.radius * std::exp(sp.sigma * z);
        if (r >= sp.radius_min && r <= sp.radius_max) return r;
      }
  }
  return sp.radius;
}

[[noreturn]] void fail(const Scenario& sc, std::size_t line, const std::string& what) {
  if (line == 0) throw Error(fmt::format("'{}': {}", sc.source.string(), what));
  throw Error(fmt::format("'{}' line {}: {}", sc.source.string(), line, what));
}

struct Drawn {
  std::vector<double> radius;
  std::vector<std::uint32_t> species;
};

Drawn draw_species(const Scenario& sc) {
  workloads::Rng rng(sc.seed ^ kRadiusStream);
  std::vector<std::vector<double>> per(sc.species.size());
  double counted_volume = 0.0, fractions = 0.0;
  bool all_fractions = true;
  std::uint64_t total = 0;
  auto check_total = [&](const SpeciesSpec& sp) {
    if (total > kMaxGenerated)
      fail(sc, sp.line,
           fmt::format("more than {} particles: check the units (radius in m, counts, "
                       "volume fractions)",
                       kMaxGenerated));
  };
  for (std::size_t k = 0; k < sc.species.size(); ++k) {
    const SpeciesSpec& sp = sc.species[k];
    if (!sp.count) {
      fractions += *sp.volume_fraction;
      continue;
    }
    all_fractions = false;
    total += *sp.count;
    check_total(sp);
    per[k].reserve(*sp.count);
    for (std::uint64_t i = 0; i < *sp.count; ++i) {
      per[k].push_back(draw_radius(sp, rng));
      counted_volume += ball_volume(per[k].back());
    }
  }
  double volume = counted_volume;
  if (fractions > 0.0) {
    if (all_fractions) {
      volume = sc.box.lx * sc.box.ly * sc.box.height / sc.box.volume_factor;
    } else {
      if (!(counted_volume > 0.0))
        fail(sc, sc.species.front().line,
             "the species given by count have no particles, so the volume fractions have "
             "nothing to refer to");
      volume = counted_volume / (1.0 - fractions);
    }
    for (std::size_t k = 0; k < sc.species.size(); ++k) {
      const SpeciesSpec& sp = sc.species[k];
      if (sp.count) continue;
      // Add particles while the volume stays closer to the target than without the next one.
      const double target = *sp.volume_fraction * volume;
      double acc = 0.0;
      for (;;) {
        const double r = draw_radius(sp, rng);
        const double v = ball_volume(r);
        if (acc + 0.5 * v > target) break;
        per[k].push_back(r);
        acc += v;
        ++total;
        check_total(sp);
      }
    }
  }
  Drawn d;
  d.radius.reserve(total);
  d.species.reserve(total);
  for (std::size_t k = 0; k < per.size(); ++k) {
    d.radius.insert(d.radius.end(), per[k].begin(), per[k].end());
    d.species.insert(d.species.end(), per[k].size(), static_cast<std::uint32_t>(k));
  }
  if (d.radius.empty())
    fail(sc, sc.species.front().line, "the species hold no particles (every count is 0)");
  return d;
}

dem::PackingBox box_for(const Scenario& sc, std::span<const double> radii) {
  if (sc.box.explicit_size) return dem::PackingBox{sc.box.lx, sc.box.ly, sc.box.height};
  return dem::paper_box(radii, sc.box.volume_factor, sc.box.aspect);
}

void line(std::string& out, std::string_view key, double v) {
  out.append(key);
  out.push_back('=');
  detail::append_double(out, v);
  out.push_back('\n');
}
void line(std::string& out, std::string_view key, std::uint64_t v) {
  out.append(key);
  out.push_back('=');
  detail::append_uint(out, v);
  out.push_back('\n');
}
void line(std::string& out, std::string_view key, std::string_view v) {
  out.append(key);
  out.push_back('=');
  out.append(v);
  out.push_back('\n');
}

// Format 2 leaves out the run-control keys (when the run stops, and its blow-up guards): they
// decide when a run ends, never how a step goes, so a run can be extended (resumed with more
// steps, another settled criterion or other guards) and stay bitwise the same up to where it
// was. Format 1 had them: checkpoints written before carry its hash (legacy_hash).
std::string canonical_text(const Scenario& sc, std::uint64_t initial_bytes_hash, int format) {
  std::string s = format == 1 ? "mgcd-scenario 1\n" : "mgcd-scenario 2\n";
  line(s, "seed", sc.seed);
  if (!sc.initial || sc.initial->format == InitialFormat::kCsv) {
    line(s, "box.explicit", std::uint64_t{sc.box.explicit_size});
    if (sc.box.explicit_size) {
      line(s, "box.lx", sc.box.lx);
      line(s, "box.ly", sc.box.ly);
      line(s, "box.height", sc.box.height);
    } else {
      line(s, "box.aspect", sc.box.aspect);
    }
    line(s, "box.volume_factor", sc.box.volume_factor);
  }
  for (std::size_t k = 0; k < sc.species.size(); ++k) {
    const SpeciesSpec& sp = sc.species[k];
    const std::string p = fmt::format("species[{}].", k);
    line(s, p + "distribution", detail::distribution_name(sp.distribution));
    line(s, p + "radius", sp.radius);
    line(s, p + "radius_min", sp.radius_min);
    line(s, p + "radius_max", sp.radius_max);
    line(s, p + "sigma", sp.sigma);
    if (sp.count) line(s, p + "count", *sp.count);
    if (sp.volume_fraction) line(s, p + "volume_fraction", *sp.volume_fraction);
    line(s, p + "density", sp.density);
  }
  if (sc.initial) {
    line(s, "initial.format", sc.initial->format == InitialFormat::kCsv ? "csv" : "lammps");
    line(s, "initial.bytes_fnv1a64", hash_hex(initial_bytes_hash));
  }
  const dem::DemParams& p = sc.params;
  line(s, "material.k_n", p.k_n);
  line(s, "material.k_s", p.k_s);
  line(s, "material.damping",
       p.damping == dem::DampingModel::kHysteretic ? "hysteretic" : "dashpot");
  if (p.damping == dem::DampingModel::kHysteretic)
    line(s, "material.gamma_n", p.gamma_n);
  else
    line(s, "material.restitution", p.restitution);
  line(s, "material.mu_pp", p.mu_pp);
  line(s, "material.mu_wall", p.mu_wall);
  line(s, "material.density", p.density);
  line(s, "run.dt", p.dt);
  line(s, "run.growing_steps", p.growing_steps);
  if (format == 1) {
    line(s, "run.total_steps", p.total_steps);
    line(s, "run.settled_ke_per_particle", p.settled_ke_per_particle);
    line(s, "run.settle_min_steps", p.settle_min_steps);
  }
  line(s, "run.skin", p.skin);
  line(s, "run.gravity", p.gravity);
  if (format == 1) {
    line(s, "run.max_speed", p.max_speed);
    line(s, "run.max_overlap_ratio", p.max_overlap_ratio);
  }
  return s;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hash_hex(std::uint64_t hash) { return fmt::format("0x{:016x}", hash); }

namespace detail {

const char* distribution_name(RadiusDistribution d) {
  switch (d) {
    case RadiusDistribution::kFixed:
      return "fixed";
    case RadiusDistribution::kUniform:
      return "uniform";
    case RadiusDistribution::kLognormal:
      return "lognormal";
  }
  return "?";
}

void finish_scenario(Scenario& sc) {
  std::uint64_t bytes_hash = 0;
  // mgcd::dem runs one density: the species' (the parser checked they agree), the CSV file's
  // key, or the LAMMPS file's atoms' (checked here).
  double density = sc.species.empty() ? 0.0 : sc.species.front().density;
  if (sc.initial) {
    InitialSpec& in = *sc.initial;
    const std::string bytes = read_all(in.file);
    bytes_hash = fnv1a64(bytes);
    const std::string name = in.file.string();
    if (in.format == InitialFormat::kCsv) {
      in.loaded = parse_initial_csv(bytes, name);
      density = in.density;
    } else {
      LammpsData d = parse_lammps_data(bytes, name);
      for (std::size_t i = 1; i < d.density.size(); ++i)
        if (d.density[i] != d.density[0])
          throw Error(
              fmt::format("'{}': atom id {} has density {}, atom id {} has {}: mgcd::dem "
                          "runs one density per simulation",
                          name, d.state.id[i], d.density[i], d.state.id[0], d.density[0]));
      density = d.density[0];
      in.loaded = std::move(d.state);
    }
  }
  sc.params.density = density;
  sc.canonical = canonical_text(sc, bytes_hash, 2);
  sc.physics_hash = fnv1a64(sc.canonical);
  sc.legacy_hash = fnv1a64(canonical_text(sc, bytes_hash, 1));
}

}  // namespace detail

void check_resume_hash(std::uint64_t checkpoint_hash, const Scenario& sc,
                       const std::filesystem::path& checkpoint) {
  if (checkpoint_hash == sc.physics_hash || checkpoint_hash == sc.legacy_hash) return;
  throw Error(fmt::format(
      "checkpoint '{}' belongs to another scenario (its hash {}, '{}' has {}): resume with the "
      "scenario that wrote it. Only run.total_steps, run.settled_ke_per_particle, "
      "run.settle_min_steps, run.max_speed, run.max_overlap_ratio and run.creep_* (and the "
      "threads, output and measure settings) may differ -- or none of them, for a checkpoint written by mgcd "
      "before run extension",
      checkpoint.string(), hash_hex(checkpoint_hash), sc.source.string(),
      hash_hex(sc.physics_hash)));
}

namespace {

// The species' particles: radii drawn per species, centres uniform in the box (x, y in [0, L),
// z in [R, H - R]), zero velocities.
dem::InitialState drawn_state(const Scenario& sc) {
  dem::InitialState s;
  Drawn d = draw_species(sc);
  s.box = box_for(sc, d.radius);
  const std::size_t n = d.radius.size();
  s.position.resize(n);
  workloads::Rng rng(sc.seed);
  const double h = s.box.height;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = d.radius[i];
    const double x = rng.uniform(0.0, s.box.lx);
    const double y = rng.uniform(0.0, s.box.ly);
    const double z = rng.uniform(std::min(r, 0.5 * h), std::max(h - r, 0.5 * h));
    s.position[i] = dem::Vec3d(x, y, z);
  }
  s.radius = std::move(d.radius);
  s.species = std::move(d.species);
  return s;
}

}  // namespace

dem::InitialState make_initial_state(const Scenario& sc) {
  dem::InitialState s = sc.initial ? sc.initial->loaded : drawn_state(sc);
  // A CSV file has no box: the [box] rule or sizes give it (a LAMMPS file's is its own).
  if (sc.initial && sc.initial->format == InitialFormat::kCsv) s.box = box_for(sc, s.radius);
  if (const std::string e = dem::validate(s, sc.params.skin); !e.empty())
    throw Error(fmt::format("'{}': the initial state cannot be run: {}", sc.source.string(), e));
  return s;
}

}  // namespace mgcd::io
