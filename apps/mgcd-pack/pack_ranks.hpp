#pragma once
// mgcd-pack over MPI ranks (built with MGCD_MPI): the RunGroup of the job's ranks and the
// PackEngine of one rank, over mgcd::dist (which alone includes mpi.h). See pack_engine.hpp
// for the contract, README "On a cluster" for the use.

#include <memory>
#include <optional>

#include "pack_engine.hpp"

namespace mgcd::apps {

/// The ranks of the MPI job (MPI is started here, and finalized with the group) when an MPI
/// launcher started this process or --decomposition was given; nullptr otherwise (MPI is then
/// never touched).
[[nodiscard]] std::unique_ptr<RunGroup> open_rank_group(const PackOptions& o);
/// Collective: rank 0 makes the whole start (the scenario's initial state primed by a
/// one-process build, or the checkpoint's state), which is spread over the ranks on the
/// --decomposition grid (auto by default).
[[nodiscard]] std::unique_ptr<PackEngine> start_rank_engine(RunGroup& group, const PackOptions& o,
                                                            const io::Scenario& sc,
                                                            std::optional<io::Checkpoint>& checkpoint);

}  // namespace mgcd::apps
