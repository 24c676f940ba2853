// Development benchmark (not a test): steps per second of a distributed run and what it
// communicates. Run under mpirun:
//   mpirun -np R mgcd_dist_throughput SCENARIO.toml [--threads T] [--warm W] [--steps K]
//          [--decomposition PxQxR|auto] [--plain] [--no-balance]
// Every rank reads the scenario; rank 0 makes the start (the scenario's initial state, primed
// by a one-process Simulation), the run is spread over the ranks, W steps are run untimed and K
// timed (between barriers). Rank 0 prints one line of key=value: ranks, threads, grid, steps,
// seconds, steps_per_s, ghost_fraction (ghosts held / particles owned, summed over ranks and
// steps), ghost_bytes_per_step and migrate_bytes_per_step (sent to other ranks, all ranks),
// builds, and the state_hash of the gathered state (the same for every rank count); then one
// line per rank: the particles it owns at the end, its stage seconds and the
// seconds it spent inside collectives (mostly waiting for the other ranks). --plain
// runs the one-process dem::Simulation instead (no partition; one rank only).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/dist/comm.hpp"
#include "mgcd/dist/distributed_simulation.hpp"
#include "mgcd/io/scenario.hpp"

namespace {

using namespace mgcd;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string scenario;
  int threads = 1;
  std::uint64_t warm = 20, steps = 200;
  std::string decomposition = "auto";
  bool plain = false;
  bool balance = true;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(k + " needs a value");
      return argv[++i];
    };
    if (k == "--threads")
      a.threads = std::stoi(val());
    else if (k == "--warm")
      a.warm = std::stoull(val());
    else if (k == "--steps")
      a.steps = std::stoull(val());
    else if (k == "--decomposition")
      a.decomposition = val();
    else if (k == "--plain")
      a.plain = true;
    else if (k == "--no-balance")
      a.balance = false;
    else if (a.scenario.empty())
      a.scenario = k;
    else
      throw std::runtime_error("unknown argument " + k);
  }
  if (a.scenario.empty()) throw std::runtime_error("usage: mgcd_dist_throughput SCENARIO.toml ...");
  return a;
}

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// A window that ends early (total_steps reached, settled, an error) would divide fewer steps'
// seconds by the steps asked for: refused, with the run's own message.
void require_all_steps(const Args& a, std::uint64_t ran, const dem::RunStatus& st) {
  if (ran != a.steps)
    throw std::runtime_error("the run ended after " + std::to_string(ran) + " of the " +
                             std::to_string(a.steps) + " timed steps (" + st.message +
                             "): raise the scenario's [run] total_steps or ask for fewer steps");
}

int run(int argc, char** argv) {
  const dist::Comm comm = dist::Comm::world();
  const Args a = parse(argc, argv);
  par::ThreadLimit limit(a.threads);
  const io::Scenario sc = io::load_scenario(a.scenario);
  dem::SimulationState start;
  if (comm.rank() == 0) start = dem::Simulation(sc.params, io::make_initial_state(sc)).state();
  if (a.plain) {
    if (comm.size() != 1) throw std::runtime_error("--plain runs on one rank");
    dem::Simulation sim(sc.params, std::move(start));
    (void)sim.run(a.warm);
    const std::uint64_t b0 = sim.rebuilds();
    sim.reset_seconds();
    const Clock::time_point t0 = Clock::now();
    const std::uint64_t k0 = sim.state().step;
    const dem::RunStatus st = sim.run(a.steps);
    const double s = seconds(t0, Clock::now());
    require_all_steps(a, sim.state().step - k0, st);
    std::printf(
        "ranks=1 threads=%d grid=plain steps=%llu seconds=%.4f steps_per_s=%.2f builds=%llu "
        "state_hash=%016llx\n",
        a.threads, static_cast<unsigned long long>(a.steps), s, a.steps / s,
        static_cast<unsigned long long>(sim.rebuilds() - b0),
        static_cast<unsigned long long>(dem::state_hash(sim.state())));
    const dem::StageSeconds& ss = sim.seconds();
    std::printf("rank=0 integrate=%.4f detect=%.4f forces=%.4f gather=%.4f\n", ss.integrate,
                ss.detect, ss.forces, ss.gather);
    return 0;
  }
  std::string error;
  const dist::GridDims dims = dist::parse_decomposition(a.decomposition, error);
  if (!error.empty()) throw std::runtime_error(error);
  dist::DistributedSimulation sim(comm, sc.params, start, dims);
  dist::BalanceOptions balance;
  balance.enabled = a.balance;
  sim.set_balance(balance);
  (void)sim.run(a.warm);
  const dist::CommStats c0 = sim.comm_stats();
  const std::uint64_t b0 = sim.local().rebuilds();
  const_cast<dem::Simulation&>(sim.local()).reset_seconds();
  comm.barrier();
  const double waited0 = dist::Comm::seconds_in_collectives();
  const Clock::time_point t0 = Clock::now();
  const std::uint64_t k0 = sim.local().state().step;
  const dem::RunStatus run_status = sim.run(a.steps);
  require_all_steps(a, sim.local().state().step - k0, run_status);
  const double waited = dist::Comm::seconds_in_collectives() - waited0;
  comm.barrier();
  const double s = seconds(t0, Clock::now());
  // Each rank's owned particles (at the end), stage seconds and seconds in collectives.
  struct RankLine {
    double owned, integrate, detect, forces, gather, collectives;
    dist::CommStats::BuildSeconds build;
    dist::CommStats::CollectiveSeconds waits;
  };
  const dem::StageSeconds& st = sim.local().seconds();
  const std::uint64_t owned_now = static_cast<std::uint64_t>(
      std::count(sim.owned().begin(), sim.owned().end(), std::uint8_t{1}));
  const dist::CommStats::BuildSeconds& b1 = sim.comm_stats().build;
  const dist::CommStats::BuildSeconds build{
      b1.file - c0.build.file,   b1.migrate - c0.build.migrate, b1.ghosts - c0.build.ghosts,
      b1.merge - c0.build.merge, b1.list - c0.build.list,       b1.apply - c0.build.apply};
  const dist::CommStats::CollectiveSeconds& w1 = sim.comm_stats().in_collectives;
  const dist::CommStats::CollectiveSeconds& w0 = c0.in_collectives;
  const dist::CommStats::CollectiveSeconds waits{
      w1.ghosts - w0.ghosts, w1.rebuild_test - w0.rebuild_test, w1.figures - w0.figures,
      w1.builds - w0.builds};
  const RankLine mine{static_cast<double>(owned_now), st.integrate, st.detect, st.forces,
                      st.gather, waited, build, waits};
  const std::vector<RankLine> lines = comm.allgather_values(std::span<const RankLine>(&mine, 1));
  const dist::CommStats& c1 = sim.comm_stats();
  const std::uint64_t ghost_bytes = comm.sum(c1.ghost_bytes - c0.ghost_bytes);
  const std::uint64_t migrate_bytes = comm.sum(c1.migrate_bytes - c0.migrate_bytes);
  const std::uint64_t ghosts = comm.sum(c1.ghost_steps - c0.ghost_steps);
  const std::uint64_t owned = comm.sum(c1.owned_steps - c0.owned_steps);
  const std::uint64_t hash = dem::state_hash(sim.gather());
  if (comm.rank() == 0) {
    const auto& d = sim.grid().dims();
    std::printf(
        "ranks=%d threads=%d grid=%dx%dx%d steps=%llu seconds=%.4f steps_per_s=%.2f "
        "ghost_fraction=%.4f ghost_bytes_per_step=%.0f migrate_bytes_per_step=%.0f "
        "builds=%llu balances=%llu state_hash=%016llx\n",
        comm.size(), a.threads, d[0], d[1], d[2], static_cast<unsigned long long>(a.steps), s,
        a.steps / s, owned > 0 ? static_cast<double>(ghosts) / owned : 0.0,
        static_cast<double>(ghost_bytes) / a.steps, static_cast<double>(migrate_bytes) / a.steps,
        static_cast<unsigned long long>(sim.local().rebuilds() - b0),
        static_cast<unsigned long long>(sim.comm_stats().balances - c0.balances),
        static_cast<unsigned long long>(hash));
    for (std::size_t r = 0; r < lines.size(); ++r)
      std::printf(
          "rank=%zu owned=%.0f integrate+ghosts=%.4f detect=%.4f forces=%.4f "
          "gather+figures=%.4f in_collectives=%.4f build: file=%.4f migrate=%.4f "
          "ghosts=%.4f merge=%.4f list=%.4f apply=%.4f collectives: ghost_update=%.4f "
          "rebuild_test=%.4f figures=%.4f builds=%.4f\n",
          r, lines[r].owned, lines[r].integrate, lines[r].detect, lines[r].forces, lines[r].gather,
          lines[r].collectives, lines[r].build.file, lines[r].build.migrate, lines[r].build.ghosts,
          lines[r].build.merge, lines[r].build.list, lines[r].build.apply,
          lines[r].waits.ghosts, lines[r].waits.rebuild_test, lines[r].waits.figures,
          lines[r].waits.builds);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  mgcd::dist::Runtime mpi(argc, argv);
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mgcd_dist_throughput: error: %s\n", e.what());
    mgcd::dist::Comm::world().abort(2);
  }
}
