#include "summary.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mgcd/dem/bed_density.hpp"
#include "mgcd/dem/measures.hpp"
#include "mgcd/io/atomic_file.hpp"

namespace mgcd::apps {

namespace {

using nlohmann::json;

// JSON has no NaN or infinity: a blown-up run reports null there.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json optional(const std::optional<std::uint64_t>& v) { return v ? json(*v) : json(nullptr); }

json decomposition(const std::optional<RanksRecord>& r) {
  if (!r) return json(nullptr);
  json waits = json::object();
  const char* names[4] = {"ghost_update", "rebuild_test", "figures", "builds"};
  for (std::size_t k = 0; k < 4; ++k) {
    json per_rank = json::array();
    for (const auto& w : r->wait_seconds) per_rank.push_back(number(w[k]));
    waits[names[k]] = per_rank;
  }
  return {{"grid", json::array({r->grid[0], r->grid[1], r->grid[2]})},
          {"wait_seconds", waits},
          {"ghost_fraction", r->ghost_fraction},
          {"ghost_bytes_per_step", r->ghost_bytes_per_step},
          {"migrate_bytes_per_step", r->migrate_bytes_per_step},
          {"peak_rss_bytes_all_ranks", optional(r->peak_rss_bytes_all_ranks)},
          {"balances", r->balances},
          {"cuts", json::array({r->cuts[0], r->cuts[1], r->cuts[2]})}};
}

}  // namespace

std::optional<std::uint64_t> peak_rss_bytes() {
  rusage u{};  // ru_maxrss: kilobytes on Linux
  if (getrusage(RUSAGE_SELF, &u) != 0 || u.ru_maxrss <= 0) return std::nullopt;
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024u;
}

double profile_bin(const dem::ParticleStore& p, const io::Scenario& sc) {
  if (sc.measure.profile_dz > 0.0) return sc.measure.profile_dz;
  const auto& r = p.target_radius;
  return r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
}

std::string summary_json(const dem::Simulation& sim, const dem::SimulationState& whole,
                         const dem::BedDensity& bd, const io::Scenario& sc, const RunRecord& run) {
  const dem::ParticleStore& p = whole.particles;
  const dem::StepStats& st = sim.last_step();
  const dem::PackingDensity& pd = bd.bed;

  json profile = {{"dz", nullptr}, {"z_lo", json::array()}, {"phi", json::array()}};
  const double dz = profile_bin(p, sc);
  if (dz > 0.0 && std::isfinite(pd.top) && pd.top > 0.0) {
    // At most 100,000 bins: a profile finer than that is not a summary.
    const auto bins = static_cast<std::size_t>(std::min(std::ceil(pd.top / dz), 1.0e5));
    const std::vector<double> phi = dem::density_profile(p, whole.box, dz, bins);
    profile["dz"] = dz;
    for (std::size_t k = 0; k < phi.size(); ++k) {
      profile["z_lo"].push_back(static_cast<double>(k) * dz);
      profile["phi"].push_back(number(phi[k]));
    }
  }

  const double steps = static_cast<double>(run.steps_run);
  const double n = static_cast<double>(p.size());
  const json rss = optional(peak_rss_bytes());
  // Per particle: of every rank's memory in a run over ranks.
  const json rss_all = run.ranks ? optional(run.ranks->peak_rss_bytes_all_ranks) : rss;
  const double stage_total = run.stages.total();
  json doc = {
      {"version", MGCD_VERSION},
      {"scenario", sc.source.string()},
      {"scenario_hash", io::hash_hex(sc.physics_hash)},
      {"state_hash", io::hash_hex(dem::state_hash(whole))},
      {"end", run.end},
      {"end_message", run.end_message},
      {"exit_code", run.exit_code},
      {"particles", p.size()},
      {"steps", sim.step_count()},
      {"total_steps", sim.params().total_steps},
      {"growing_steps", sim.params().growing_steps},
      {"simulated_time", sim.time()},
      {"resumed_from_step", run.resumed_from ? json(*run.resumed_from) : json(nullptr)},
      {"threads", run.threads},
      {"wall_seconds", run.wall_seconds},
      {"run_wall_seconds", run.earlier_wall_seconds + run.wall_seconds},
      {"steps_run", run.steps_run},
      {"steps_per_second", run.wall_seconds > 0.0 ? json(steps / run.wall_seconds) : json(nullptr)},
      {"particle_steps_per_second",
       run.wall_seconds > 0.0 ? json(n * steps / run.wall_seconds) : json(nullptr)},
      {"peak_rss_bytes", rss},
      {"peak_rss_bytes_per_particle",
       n > 0.0 && !rss_all.is_null() ? json(rss_all.get<double>() / n) : json(nullptr)},
      {"split_steps", run.stages.split_steps},
      {"stage_seconds",
       {{"detect", run.stages.detect},
        {"forces", run.stages.forces},
        {"gather", run.stages.gather},
        {"integrate", run.stages.integrate},
        {"output", run.output_seconds},
        {"other", std::max(0.0, run.wall_seconds - stage_total - run.output_seconds)}}},
      {"packing_density",
       {{"value", number(pd.density)},
        {"top", number(pd.top)},
        {"plane", number(pd.plane)},
        {"below_top", sc.measure.below_top},
        {"highest_top", number(bd.highest_top)},
        {"airborne", bd.airborne}}},
      {"profile", profile},
      {"kinetic_energy", number(st.kinetic_translational + st.kinetic_rotational)},
      {"kinetic_energy_translational", number(st.kinetic_translational)},
      {"kinetic_energy_rotational", number(st.kinetic_rotational)},
      {"contacts", st.contacts},
      {"wall_contacts", st.wall_contacts},
      {"max_overlap", number(st.max_overlap)},
      {"max_overlap_ratio", number(st.max_overlap_ratio)},
      {"neighbor_builds", sim.rebuilds()},
      {"frames", run.frames},
      {"checkpoint", run.checkpoint_step
                         ? json{{"file", run.checkpoint_file}, {"step", *run.checkpoint_step}}
                         : json(nullptr)},
      {"warnings", run.warnings},
      {"ranks", run.ranks ? run.ranks->ranks : 1},
      {"decomposition", decomposition(run.ranks)},
  };
  return doc.dump(2) + "\n";
}

double earlier_wall_seconds(const std::filesystem::path& file, std::uint64_t resume_step) {
  std::ifstream in(file);
  if (!in) return 0.0;
  const json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object() || !doc.contains("steps") || !doc["steps"].is_number_unsigned() ||
      doc["steps"].get<std::uint64_t>() != resume_step)
    return 0.0;
  for (const char* key : {"run_wall_seconds", "wall_seconds"})
    if (doc.contains(key) && doc[key].is_number() && doc[key].get<double>() >= 0.0)
      return doc[key].get<double>();
  return 0.0;
}

void write_summary(const std::filesystem::path& file, const std::string& text) {
  io::AtomicFile f(file, /*overwrite=*/true);
  f.write(text);
  f.commit();
}

}  // namespace mgcd::apps
