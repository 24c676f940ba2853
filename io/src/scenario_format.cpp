// A parsed scenario written back as TOML: every key explicit (defaults filled in), numbers as
// their shortest round-trip text, so that parsing the text gives the same scenario and the same
// physics hash (the fuzz target tests/fuzz/fuzz_scenario.cpp checks exactly that).
#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "csv_rows.hpp"
#include "scenario_build.hpp"
#include "mgcd/io/scenario.hpp"

namespace mgcd::io {

namespace {

// A TOML float: the shortest text that reads back bitwise equal, with ".0" where it would
// otherwise read as an integer.
std::string number(double v) {
  std::string s;
  detail::append_double(s, v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 'n': inf, nan
  return s;
}

// A TOML basic string (the parsed text is valid UTF-8: only quotes, backslashes and control
// characters need escapes).
std::string toml_string(std::string_view v) {
  std::string s = "\"";
  for (const char c : v) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      s.push_back('\\');
      s.push_back(c);
    } else if (u < 0x20 || u == 0x7F) {
      s += fmt::format("\\u{:04X}", u);
    } else {
      s.push_back(c);
    }
  }
  return s + "\"";
}

void key(std::string& out, std::string_view name, std::string_view value) {
  out += fmt::format("{} = {}\n", name, value);
}
void key(std::string& out, std::string_view name, double value) { key(out, name, number(value)); }
void key(std::string& out, std::string_view name, std::uint64_t value) {
  key(out, name, std::to_string(value));
}

void box_table(std::string& out, const Scenario& sc) {
  const BoxSpec& b = sc.box;
  out += "\n[box]\n";
  if (b.explicit_size) {
    key(out, "lx", b.lx);
    key(out, "ly", b.ly);
    key(out, "height", b.height);
  } else {
    key(out, "aspect", b.aspect);
  }
  // With explicit sizes and species given by count the parser refuses volume_factor (it has no
  // effect there), so it is left at its default.
  bool all_fractions = !sc.species.empty();
  for (const SpeciesSpec& sp : sc.species) all_fractions = all_fractions && !sp.count;
  if (!b.explicit_size || sc.initial || all_fractions) key(out, "volume_factor", b.volume_factor);
}

void species_table(std::string& out, const SpeciesSpec& sp) {
  out += "\n[[species]]\n";
  key(out, "name", toml_string(sp.name));
  key(out, "distribution", toml_string(detail::distribution_name(sp.distribution)));
  switch (sp.distribution) {
    case RadiusDistribution::kFixed:
      key(out, "radius", sp.radius);
      break;
    case RadiusDistribution::kUniform:
      key(out, "radius_min", sp.radius_min);
      key(out, "radius_max", sp.radius_max);
      break;
    case RadiusDistribution::kLognormal:
      key(out, "radius", sp.radius);
      key(out, "sigma", sp.sigma);
      key(out, "radius_min", sp.radius_min);
      key(out, "radius_max", sp.radius_max);
      break;
  }
  if (sp.count) key(out, "count", *sp.count);
  if (sp.volume_fraction) key(out, "volume_fraction", *sp.volume_fraction);
  key(out, "density", sp.density);
}

}  // namespace

std::string format_scenario(const Scenario& sc) {
  std::string out = "# written by mgcd::io::format_scenario\n";
  key(out, "seed", sc.seed);
  key(out, "threads", static_cast<std::uint64_t>(sc.threads));
  const bool lammps = sc.initial && sc.initial->format == InitialFormat::kLammps;
  if (!lammps) box_table(out, sc);
  for (const SpeciesSpec& sp : sc.species) species_table(out, sp);
  if (sc.initial) {
    out += "\n[initial]\n";
    key(out, "file", toml_string(std::filesystem::absolute(sc.initial->file).string()));
    key(out, "format", toml_string(lammps ? "lammps" : "csv"));
    if (!lammps) key(out, "density", sc.initial->density);
  }
  const dem::DemParams& p = sc.params;
  out += "\n[material]\n";
  key(out, "k_n", p.k_n);
  key(out, "k_s", p.k_s);
  if (p.damping == dem::DampingModel::kHysteretic) {
    key(out, "damping", toml_string("hysteretic"));
    key(out, "gamma_n", p.gamma_n);
  } else {
    key(out, "damping", toml_string("dashpot"));
    key(out, "restitution", p.restitution);
  }
  key(out, "mu_pp", p.mu_pp);
  key(out, "mu_wall", p.mu_wall);
  out += "\n[run]\n";
  key(out, "dt", p.dt);
  key(out, "growing_steps", p.growing_steps);
  key(out, "total_steps", p.total_steps);
  key(out, "settled_ke_per_particle", p.settled_ke_per_particle);
  key(out, "settle_min_steps", p.settle_min_steps);
  key(out, "skin", p.skin);
  key(out, "gravity", p.gravity);
  key(out, "max_speed", p.max_speed);
  key(out, "max_overlap_ratio", p.max_overlap_ratio);
  if (sc.creep.on()) {
    key(out, "creep_phi_change", sc.creep.phi_change);
    key(out, "creep_window", sc.creep.window);
    key(out, "creep_ke_per_particle", sc.creep.ke_per_particle);
  }
  out += "\n[measure]\n";
  key(out, "below_top", sc.measure.below_top);
  key(out, "profile_dz", sc.measure.profile_dz);
  const OutputSpec& o = sc.output;
  out += "\n[output]\n";
  key(out, "folder", toml_string(o.folder));
  key(out, "frame_interval", o.frame_interval);
  key(out, "contacts", o.contacts ? "true" : "false");
  key(out, "checkpoint_interval", o.checkpoint_interval);
  key(out, "progress_interval", o.progress_interval);
  key(out, "history_interval", o.history_interval);
  return out;
}

}  // namespace mgcd::io
