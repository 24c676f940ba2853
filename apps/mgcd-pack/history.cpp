#include "history.hpp"

#include <fmt/format.h>

#include <fstream>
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

History::History(std::filesystem::path file, bool keep_existing, std::uint64_t resume_step)
    : file_(std::move(file)) {
  if (!keep_existing) return;
  std::ifstream in(file_);
  std::string line;
  if (!in || !std::getline(in, line) || line != kHeader) return;  // none, or not ours: anew
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::uint64_t step = std::stoull(line.substr(0, line.find(',')));
    if (step > resume_step) break;
    rows_.push_back(line);
    last_step_ = step;
  }
}

void History::record(const dem::Simulation& sim, const io::Scenario& sc) {
  const std::uint64_t step = sim.step_count();
  if (step == last_step_) return;
  const dem::StepStats& st = sim.last_step();
  const dem::BedDensity bd = dem::bed_density(sim, sc.measure.below_top);
  rows_.push_back(fmt::format(
      "{},{:.9g},{},{:.9g},{:.9g},{:.9g},{},{},{:.6g},{:.6g},{:.6f},{:.9g},{},{:.9g},{}", step,
      sim.time(), sim.stage() == dem::Stage::kGrowing ? "growing" : "settling",
      st.kinetic_translational + st.kinetic_rotational, st.kinetic_translational,
      st.kinetic_rotational, st.contacts, st.wall_contacts, st.max_overlap, st.max_overlap_ratio,
      bd.bed.density, bd.bed.top, sim.rebuilds(), bd.highest_top, bd.airborne));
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
