#pragma once
// history.csv: one row every output.history_interval steps (and one at the end; the statistics
// are those of the step just made, so there is no row for step 0) with what a user watches
// while a bed settles -- kinetic energy, contacts, overlap and the Eq. 17 packing density -- so
// that "has it settled, and would stopping earlier change phi?" is answered from the run
// folder. The file is rewritten atomically after each row (a few hundred rows of ~200 bytes): a
// killed run leaves a complete file. A resumed run keeps the earlier run's rows up to its
// checkpoint's step (from its own folder's file, or from the file beside the checkpoint when it
// continues in another folder) and drops any written after it, so that its history.csv -- and
// the creep rule that reads it (creep.hpp) -- is that of an uninterrupted run.
//
// Columns: step, time (s), stage (growing while the radii are below their targets, then
// settling), kinetic_energy, kinetic_translational, kinetic_rotational (J), contacts,
// wall_contacts, max_overlap (m), max_overlap_ratio, packing_density (Eq. 17 under the bed's
// top, dem/bed_density.hpp; 0 while the bed is lower than measure.below_top), top (the bed's, m),
// neighbor_builds, highest_top (all spheres, m), airborne (spheres without contact above the
// bed's top).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "creep.hpp"
#include "mgcd/dem/bed_density.hpp"
#include "mgcd/dem/simulation.hpp"

namespace mgcd::apps {

class History {
 public:
  /// With `earlier` (a resumed run: its own folder's file, or the one beside the checkpoint) the
  /// rows of that file up to `resume_step` are kept, if it is there and is a history.csv;
  /// otherwise the file starts anew at the first record().
  History(std::filesystem::path file, const std::filesystem::path& earlier,
          std::uint64_t resume_step);

  /// Appends the row for the simulation's current step (once per step), with the bed's Eq. 17
  /// density (a run over ranks: of the gathered bed), and rewrites the file.
  void record(const dem::Simulation& sim, const dem::BedDensity& bed);

  /// The rows so far as the creep rule reads them.
  [[nodiscard]] const std::vector<HistorySample>& samples() const noexcept { return samples_; }

 private:
  void write() const;

  std::filesystem::path file_;
  std::vector<std::string> rows_;
  std::vector<HistorySample> samples_;
  std::uint64_t last_step_ = ~std::uint64_t{0};
};

}  // namespace mgcd::apps
