#include "mgcd/dist/distributed_simulation.hpp"

#include <stdexcept>

#include "rank_partition.hpp"

namespace mgcd::dist {

namespace {

BrickGrid make_grid(const Comm& comm, const dem::SimulationState& whole, GridDims dims) {
  const StateHead head = broadcast_head(comm, whole);
  if (dims == GridDims{0, 0, 0}) dims = auto_dims(head.box, comm.size());
  const BrickGrid grid(head.box, dims);
  if (grid.ranks() != comm.size())
    throw std::invalid_argument("decomposition " + std::to_string(dims[0]) + "x" +
                                std::to_string(dims[1]) + "x" + std::to_string(dims[2]) + " has " +
                                std::to_string(grid.ranks()) + " bricks for " +
                                std::to_string(comm.size()) + " ranks");
  return grid;
}

}  // namespace

DistributedSimulation::DistributedSimulation(const Comm& comm, const dem::DemParams& params,
                                             const dem::SimulationState& whole, GridDims dims,
                                             const dem::SimulationOptions& options)
    : comm_(comm),
      partition_(std::make_unique<RankPartition>(comm, make_grid(comm, whole, dims))) {
  sim_ = std::make_unique<dem::Simulation>(params, partition_->distribute(whole, params.skin),
                                           options);
  sim_->set_partition(partition_.get());
}

DistributedSimulation::~DistributedSimulation() = default;

dem::RunStatus DistributedSimulation::step() { return sim_->step(); }
dem::RunStatus DistributedSimulation::run(std::uint64_t n) { return sim_->run(n); }
dem::RunStatus DistributedSimulation::run_to_end() { return sim_->run_to_end(); }

dem::SimulationState DistributedSimulation::gather() const {
  return partition_->gather(sim_->state(), /*to_root=*/false);
}

dem::SimulationState DistributedSimulation::gather_to_root() const {
  return partition_->gather(sim_->state(), /*to_root=*/true);
}

const std::vector<std::uint8_t>& DistributedSimulation::owned() const noexcept {
  return partition_->owned();
}

const std::vector<std::uint64_t>& DistributedSimulation::global_slot() const noexcept {
  return partition_->global_slot();
}

const CommStats& DistributedSimulation::comm_stats() const noexcept { return partition_->stats; }

const BrickGrid& DistributedSimulation::grid() const noexcept { return partition_->grid(); }

void DistributedSimulation::set_balance(const BalanceOptions& o) { partition_->set_balance(o); }

}  // namespace mgcd::dist
