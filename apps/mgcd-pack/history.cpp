#include "history.hpp"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>
#include <string_view>

#include "mgcd/dem/bed_density.hpp"
#include "mgcd/io/atomic_file.hpp"

namespace mgcd::apps {

namespace {

constexpr std::string_view kHeader =
    "step,time,stage,kinetic_energy,kinetic_translational,kinetic_rotational,contacts,"
    "wall_contacts,max_overlap,max_overlap_ratio,packing_density,top,neighbor_builds,highest_top,"
    "airborne";

}  // namespace

History::History(std::filesystem::path file, const std::filesystem::path& earlier,
                 std::uint64_t resume_step)
    : file_(std::move(file)) {
  if (earlier.empty()) return;
  std::ifstream in(earlier);
  std::string line;
  if (!in || !std::getline(in, line) || line != kHeader) return;  // none, or not ours: anew
  std::vector<std::string> rows;
  std::vector<HistorySample> samples;
  try {
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const HistorySample s = parse_history_sample(line);
      if (s.step > resume_step) break;
      rows.push_back(line);
      samples.push_back(s);
    }
  } catch (const std::invalid_argument&) {
    return;  // not a file this program wrote: start anew rather than carry a broken row
  }
  rows_ = std::move(rows);
  samples_ = std::move(samples);
  if (!samples_.empty()) last_step_ = samples_.back().step;
}

void History::record(const dem::Simulation& sim, const dem::BedDensity& bd) {
  const std::uint64_t step = sim.step_count();
  if (step == last_step_) return;
  const dem::StepStats& st = sim.last_step();
  rows_.push_back(fmt::format(
      "{},{:.9g},{},{:.9g},{:.9g},{:.9g},{},{},{:.6g},{:.6g},{:.6f},{:.9g},{},{:.9g},{}", step,
      sim.time(), sim.stage() == dem::Stage::kGrowing ? "growing" : "settling",
      st.kinetic_translational + st.kinetic_rotational, st.kinetic_translational,
      st.kinetic_rotational, st.contacts, st.wall_contacts, st.max_overlap, st.max_overlap_ratio,
      bd.bed.density, bd.bed.top, sim.rebuilds(), bd.highest_top, bd.airborne));
  samples_.push_back(parse_history_sample(rows_.back()));
  last_step_ = step;
  write();
}

void History::write() const {
  io::AtomicFile f(file_, /*overwrite=*/true);
  f.write(kHeader);
  f.write("\n");
  for (const std::string& r : rows_) {
    f.write(r);
    f.write("\n");
  }
  f.commit();
}

}  // namespace mgcd::apps
