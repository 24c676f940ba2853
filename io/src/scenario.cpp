// Parsing a scenario: one function per section, each reading its keys through a Section (known
// keys, types, ranges), then the checks across keys and sections, then dem's own validation as
// a last line of defence. Defaults live here and in README's table, nowhere else.
#include "mgcd/io/scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "file_read.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/initial_files.hpp"
#include "scenario_build.hpp"
#include "scenario_reader.hpp"

namespace mgcd::io {

namespace {

using detail::Range;
using detail::Section;
namespace fs = std::filesystem;

constexpr std::uint64_t kU64Max = std::numeric_limits<std::uint64_t>::max();
// Particle counts: dem indexes slots with uint32 (one value is reserved).
constexpr std::uint64_t kMaxParticles = 0xFFFFFFFEull;

void read_box(const Section& s, BoxSpec& box) {
  s.allow({"volume_factor", "aspect", "lx", "ly", "height"});
  const auto lx = s.number("lx", "m", Range::positive());
  const auto ly = s.number("ly", "m", Range::positive());
  const auto h = s.number("height", "m", Range::positive());
  const int given = int(lx.has_value()) + int(ly.has_value()) + int(h.has_value());
  if (given != 0 && given != 3)
    s.fail(!lx ? "lx" : (!ly ? "ly" : "height"),
           "explicit box sizes need all three of lx, ly and height (m)");
  box.explicit_size = given == 3;
  if (box.explicit_size) {
    box.lx = *lx;
    box.ly = *ly;
    box.height = *h;
    if (s.has("aspect")) s.fail("aspect", "has no effect with explicit sizes (lx, ly, height)");
  }
  box.volume_factor = s.number_or("volume_factor", 2.0, "1", Range::between(1.0, 1.0e308, true));
  box.aspect = s.number_or("aspect", 2.0, "1", Range::positive());
}

SpeciesSpec read_species(const Section& s, std::size_t k) {
  s.allow({"name", "radius", "distribution", "radius_min", "radius_max", "sigma", "count",
           "volume_fraction", "density"});
  SpeciesSpec sp;
  sp.line = s.line();
  sp.name = s.string("name").value_or(fmt::format("species{}", k));
  const std::string dist =
      s.choice("distribution", {"fixed", "uniform", "lognormal"}).value_or("fixed");
  const auto radius = s.number("radius", "m", Range::positive());
  const auto rmin = s.number("radius_min", "m", Range::positive());
  const auto rmax = s.number("radius_max", "m", Range::positive());
  const auto sigma = s.number("sigma", "1", Range::between(0.0, 2.0, true));
  auto forbid = [&](bool present, std::string_view key) {
    if (present)
      s.fail(key, fmt::format("has no effect with distribution = \"{}\"", dist));
  };
  if (dist == "fixed") {
    sp.distribution = RadiusDistribution::kFixed;
    if (!radius) s.fail_here("radius (m) is required");
    forbid(rmin.has_value(), "radius_min");
    forbid(rmax.has_value(), "radius_max");
    forbid(sigma.has_value(), "sigma");
    sp.radius = sp.radius_min = sp.radius_max = *radius;
  } else if (dist == "uniform") {
    sp.distribution = RadiusDistribution::kUniform;
    forbid(radius.has_value(), "radius");
    forbid(sigma.has_value(), "sigma");
    if (!rmin || !rmax)
      s.fail_here("distribution = \"uniform\" needs radius_min and radius_max (m)");
    if (!(*rmin < *rmax)) s.fail("radius_max", fmt::format("must be > radius_min = {}", *rmin));
    sp.radius_min = *rmin;
    sp.radius_max = *rmax;
    sp.radius = 0.5 * *rmin + 0.5 * *rmax;  // (the sum of two near 1e308 would overflow)
  } else {
    sp.distribution = RadiusDistribution::kLognormal;
    if (!radius || !sigma)
      s.fail_here("distribution = \"lognormal\" needs radius (the median, m) and sigma (1)");
    sp.radius = *radius;
    sp.sigma = *sigma;
    sp.radius_min = rmin.value_or(*radius * std::exp(-3.0 * *sigma));
    sp.radius_max = rmax.value_or(*radius * std::exp(3.0 * *sigma));
    // The bounds made from the median must be ones the keys themselves accept (a scenario
    // written back gives them as keys).
    if (!rmin && !Range::positive().contains(sp.radius_min))
      s.fail("radius", fmt::format("gives radius_min = radius exp(-3 sigma) = {}, not > 0: give "
                                   "radius_min (m)",
                                   sp.radius_min));
    if (!rmax && !Range::positive().contains(sp.radius_max))
      s.fail("radius", fmt::format("gives radius_max = radius exp(3 sigma) = {}, above 1e308: "
                                   "give radius_max (m)",
                                   sp.radius_max));
    if (!(sp.radius_min < sp.radius))
      s.fail("radius_min", fmt::format("must be < radius = {} (the median)", sp.radius));
    if (!(sp.radius_max > sp.radius))
      s.fail("radius_max", fmt::format("must be > radius = {} (the median)", sp.radius));
  }
  sp.count = s.integer("count", "particles", 0, kMaxParticles);
  sp.volume_fraction = s.number("volume_fraction", "1", Range::between(0.0, 1.0, true));
  if (sp.count && sp.volume_fraction)
    s.fail("volume_fraction", "give either count or volume_fraction, not both");
  if (!sp.count && !sp.volume_fraction)
    s.fail_here("count (particles) or volume_fraction (1) is required");
  sp.density = s.number_or("density", 7800.0, "kg/m^3", Range::positive());
  return sp;
}

void read_material(const Section& s, dem::DemParams& p) {
  s.allow({"k_n", "k_s", "damping", "gamma_n", "restitution", "mu_pp", "mu_wall"});
  p.k_n = s.number_or("k_n", 1.0e7, "N/m", Range::positive());
  p.k_s = s.number_or("k_s", 1.0e7, "N/m", Range::non_negative());
  const std::string damping = s.choice("damping", {"hysteretic", "dashpot"}).value_or("hysteretic");
  if (damping == "hysteretic") {
    p.damping = dem::DampingModel::kHysteretic;
    if (s.has("restitution"))
      s.fail("restitution",
             "applies to damping = \"dashpot\" (the hysteretic law takes gamma_n)");
    p.gamma_n = s.number_or("gamma_n", 0.7, "1", Range::between(0.0, 1.0, false, true));
  } else {
    p.damping = dem::DampingModel::kLinearDashpot;
    if (s.has("gamma_n"))
      s.fail("gamma_n", "applies to damping = \"hysteretic\" (the dashpot takes restitution)");
    p.restitution = s.number_or("restitution", 0.3, "1", Range::between(0.0, 1.0, true, false));
  }
  p.mu_pp = s.number_or("mu_pp", 0.0, "1", Range::non_negative());
  p.mu_wall = s.number_or("mu_wall", 0.5, "1", Range::non_negative());
}

void read_run(const Section& s, dem::DemParams& p, CreepRule& creep) {
  s.allow({"dt", "growing_steps", "total_steps", "settled_ke_per_particle", "settle_min_steps",
           "skin", "gravity", "max_speed", "max_overlap_ratio", "creep_phi_change",
           "creep_window", "creep_ke_per_particle"});
  p.dt = s.number_or("dt", 1.0e-5, "s", Range::positive());
  p.growing_steps = s.integer_or("growing_steps", 20000, "steps", 0, kU64Max);
  p.total_steps = s.integer_or("total_steps", 300000, "steps", 0, kU64Max);
  if (p.total_steps < p.growing_steps)
    s.fail(s.has("total_steps") ? "total_steps" : "growing_steps",
           fmt::format("total_steps = {} must be >= growing_steps = {} (the total includes the "
                       "growing stage)",
                       p.total_steps, p.growing_steps));
  p.settled_ke_per_particle =
      s.number_or("settled_ke_per_particle", 0.0, "J", Range::non_negative());
  p.settle_min_steps = s.integer_or("settle_min_steps", 1000, "steps", 0, kU64Max);
  p.skin = s.number_or("skin", 0.005, "m", Range::positive());
  p.gravity = s.number_or("gravity", 9.8, "m/s^2", Range::non_negative());
  p.max_speed = s.number_or("max_speed", 100.0, "m/s", Range::positive());
  p.max_overlap_ratio = s.number_or("max_overlap_ratio", 0.2, "1", Range::between(0.0, 1.0, true));
  creep.phi_change = s.number_or("creep_phi_change", 0.0, "1", Range::between(0.0, 1.0, false, true));
  creep.window = s.number_or("creep_window", 0.2, "1", Range::between(0.0, 1.0, true));
  creep.ke_per_particle = s.number_or("creep_ke_per_particle", 0.0, "J", Range::non_negative());
  for (const char* key : {"creep_window", "creep_ke_per_particle"})
    if (s.has(key) && !creep.on())
      s.fail(key, "applies with creep_phi_change > 0 (the creep rule is off without it)");
}

void read_measure(const Section& s, MeasureSpec& m) {
  s.allow({"below_top", "profile_dz"});
  m.below_top = s.number_or("below_top", 0.3, "m", Range::non_negative());
  m.profile_dz = s.number_or("profile_dz", 0.0, "m", Range::non_negative());
}

void read_output(const Section& s, OutputSpec& o, const fs::path& scenario) {
  s.allow({"folder", "frame_interval", "contacts", "checkpoint_interval", "progress_interval",
           "history_interval"});
  o.folder = s.string("folder").value_or((fs::path("runs") / scenario.stem()).string());
  if (o.folder.empty()) s.fail("folder", "must not be empty");
  o.frame_interval = s.integer_or("frame_interval", 10000, "steps", 0, kU64Max);
  o.contacts = s.boolean("contacts").value_or(false);
  o.checkpoint_interval = s.integer_or("checkpoint_interval", 50000, "steps", 0, kU64Max);
  o.progress_interval = s.number_or("progress_interval", 5.0, "s", Range::non_negative());
  o.history_interval = s.integer_or("history_interval", 1000, "steps", 0, kU64Max);
}

void read_initial(const Section& s, InitialSpec& in, const fs::path& base_dir) {
  s.allow({"file", "format", "density"});
  const auto file = s.string("file");
  if (!file || file->empty()) s.fail_here("file (a CSV or LAMMPS data file) is required");
  in.file = fs::path(*file).is_absolute() ? fs::path(*file) : base_dir / *file;
  std::error_code ec;
  const fs::file_status status = fs::status(in.file, ec);
  if (!fs::exists(status)) s.fail("file", fmt::format("'{}' does not exist", in.file.string()));
  if (fs::is_directory(status))
    s.fail("file", fmt::format("'{}' is a directory", in.file.string()));
  std::string format = s.choice("format", {"auto", "csv", "lammps"}).value_or("auto");
  if (format == "auto") {
    std::string ext = in.file.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    format = ext == ".csv" ? "csv" : "lammps";
  }
  in.format = format == "csv" ? InitialFormat::kCsv : InitialFormat::kLammps;
  if (in.format == InitialFormat::kLammps && s.has("density"))
    s.fail("density", "a LAMMPS data file gives each atom's density; density is for CSV files");
  in.density = s.number_or("density", 7800.0, "kg/m^3", Range::positive());
}

void check_species(const Section& top, const std::vector<SpeciesSpec>& species,
                   const BoxSpec& box, const toml::array& tables) {
  double fractions = 0.0;
  bool all_fractions = true, any_fraction = false;
  for (const SpeciesSpec& sp : species) {
    if (sp.volume_fraction) {
      fractions += *sp.volume_fraction;
      any_fraction = true;
    } else {
      all_fractions = false;
    }
  }
  const Section first(top.source(), tables.front().as_table(), "species[0]");
  for (std::size_t k = 1; k < species.size(); ++k)
    if (species[k].density != species[0].density) {
      const Section sk(top.source(), tables[k].as_table(), fmt::format("species[{}]", k));
      sk.fail("density", fmt::format("= {} differs from species[0].density = {}: mgcd::dem runs "
                                     "one density per simulation",
                                     species[k].density, species[0].density));
    }
  if (any_fraction && all_fractions) {
    if (!box.explicit_size)
      first.fail("volume_fraction",
                 "when every species is given by volume_fraction, the particles' volume comes "
                 "from an explicit box (lx, ly, height) / volume_factor; give the box sizes or "
                 "a count for some species");
    if (std::abs(fractions - 1.0) > 1e-9)
      first.fail("volume_fraction",
                 fmt::format("the species' volume fractions sum to {}, must sum to 1", fractions));
  } else if (any_fraction && !(fractions < 1.0)) {
    first.fail("volume_fraction",
               fmt::format("the volume fractions sum to {}: with species given by count they "
                           "must sum to less than 1",
                           fractions));
  }
  if (box.explicit_size && !all_fractions && top.has("box")) {
    const Section b(top.source(), top.table("box"), "box");
    if (b.has("volume_factor"))
      b.fail("volume_factor",
             "has no effect with explicit sizes and species given by count (it sets the "
             "particles' volume only when every species is given by volume_fraction)");
  }
}

}  // namespace

Scenario parse_scenario(std::string_view text, std::string_view source, const fs::path& base_dir) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    detail::scenario_error(source, e.source(),
                           fmt::format("not valid TOML: {}", e.description()));
  }
  Scenario sc;
  sc.source = fs::path(source);
  const Section top(source, &doc, "", toml::source_region{{1, 1}, {1, 1}, {}});
  top.allow({"seed", "threads", "box", "species", "material", "run", "measure", "output",
             "initial"});
  sc.seed = top.integer_or("seed", 1, "", 0, kU64Max);
  sc.threads = static_cast<int>(top.integer_or("threads", 0, "threads", 0, 1u << 20));

  const toml::table* box_table = top.table("box");
  read_box(Section(source, box_table, "box"), sc.box);

  const toml::array* species = top.table_array("species");
  const toml::table* initial = top.table("initial");
  if (initial != nullptr) {
    const Section s(source, initial, "initial");
    if (species != nullptr)
      s.fail_here("the particles come either from [[species]] tables or from an [initial] "
                  "file, not both");
    InitialSpec in;
    read_initial(s, in, base_dir);
    if (in.format == InitialFormat::kLammps && box_table != nullptr)
      Section(source, box_table, "box")
          .fail_here("the box comes from the LAMMPS data file ([initial]); remove [box]");
    sc.initial = std::move(in);
  } else {
    if (species == nullptr)
      top.fail_here("no particles: add [[species]] tables (radius, count) or an [initial] file");
    for (std::size_t k = 0; k < species->size(); ++k)
      sc.species.push_back(read_species(
          Section(source, (*species)[k].as_table(), fmt::format("species[{}]", k),
                  (*species)[k].source()),
          k));
    check_species(top, sc.species, sc.box, *species);
  }

  read_material(Section(source, top.table("material"), "material"), sc.params);
  read_run(Section(source, top.table("run"), "run"), sc.params, sc.creep);
  read_measure(Section(source, top.table("measure"), "measure"), sc.measure);
  read_output(Section(source, top.table("output"), "output"), sc.output, sc.source);
  if (sc.creep.on() && sc.output.history_interval == 0)
    Section(source, top.table("run"), "run")
        .fail("creep_phi_change",
              "the creep rule is judged on history.csv's rows: it needs output.history_interval "
              "> 0");
  detail::finish_scenario(sc);  // Reads the initial file, sets the density, the hash.
  if (const std::string e = dem::validate(sc.params); !e.empty())
    throw Error(fmt::format("'{}': {}", source, e));
  return sc;
}

Scenario load_scenario(const fs::path& path) {
  const std::string text = detail::read_all(path);
  return parse_scenario(text, path.string(), path.parent_path());
}

}  // namespace mgcd::io
