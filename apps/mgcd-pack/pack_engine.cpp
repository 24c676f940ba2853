#include "pack_engine.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>
#include <utility>

#if MGCD_HAVE_MPI
#include "pack_ranks.hpp"
#endif

namespace mgcd::apps {

namespace {

// One process: the collectives are the plain calls.
class LocalEngine final : public PackEngine {
 public:
  explicit LocalEngine(dem::Simulation sim) : sim_(std::move(sim)) {}
  [[nodiscard]] const dem::Simulation& sim() const override { return sim_; }
  void step() override { (void)sim_.step(); }
  void end_settled(std::string message) override { sim_.end_settled(std::move(message)); }
  void reset_seconds() override { sim_.reset_seconds(); }
  [[nodiscard]] std::uint64_t particles() const override { return sim_.particles().size(); }
  [[nodiscard]] const std::vector<std::string>& warnings() const override {
    return sim_.warnings();
  }
  [[nodiscard]] bool levels_ready() const override { return sim_.detect_stats().n > 0; }
  [[nodiscard]] dem::BedDensity bed_density(double below_top) override {
    return dem::bed_density(sim_, below_top);
  }
  [[nodiscard]] const dem::SimulationState* whole_state() override { return &sim_.state(); }
  void write_frame(io::VtuSeries& series, RunGroup& /*group*/) override { series.write_frame(sim_); }

 private:
  dem::Simulation sim_;
};

#if !MGCD_HAVE_MPI
// The processes an MPI launcher started (its environment), without asking MPI.
int launcher_processes() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v); s != nullptr && *s != '\0') return std::atoi(s);
  return 1;
}
#endif

}  // namespace

dem::Simulation make_simulation(const PackOptions& o, const io::Scenario& sc,
                                std::optional<io::Checkpoint>& checkpoint) {
  try {
    if (checkpoint) return dem::Simulation(sc.params, std::move(checkpoint->state));
    return dem::Simulation(sc.params, io::make_initial_state(sc));
  } catch (const std::invalid_argument& e) {
    throw AppError(fmt::format("'{}': {}", o.scenario, e.what()));
  }
}

std::unique_ptr<RunGroup> open_group(const PackOptions& o) {
#if MGCD_HAVE_MPI
  if (std::unique_ptr<RunGroup> ranks = open_rank_group(o)) return ranks;
  return std::make_unique<RunGroup>();
#else
  if (!o.decomposition.empty())
    throw AppError(
        "--decomposition needs an mgcd-pack built with MPI (this one was not: install OpenMPI "
        "with `bash .ci/install-deps --mpi` and configure again)");
  if (const int n = launcher_processes(); n > 1)
    throw AppError(fmt::format(
        "started by an MPI launcher as one of {} processes, but this mgcd-pack was built "
        "without MPI: each would run the whole packing into the same folder",
        n));
  return std::make_unique<RunGroup>();
#endif
}

std::unique_ptr<PackEngine> start_engine(RunGroup& group, const PackOptions& o,
                                         const io::Scenario& sc,
                                         std::optional<io::Checkpoint>& checkpoint) {
#if MGCD_HAVE_MPI
  // One rank without --decomposition is one process (no partition, as without mpirun).
  if (group.size() > 1 || !o.decomposition.empty())
    return start_rank_engine(group, o, sc, checkpoint);
#endif
  std::unique_ptr<PackEngine> engine;
  group.together([&] { engine = std::make_unique<LocalEngine>(make_simulation(o, sc, checkpoint)); });
  return engine;
}

}  // namespace mgcd::apps
