#include "mgcd/dem/step_profile.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "mgcd/dem/simulation.hpp"

namespace mgcd::dem {

namespace {

// Parallel calls of more than one piece: their work and their critical path. (A call of one
// piece is serial: its wall time is its work and its path.)
double multi_work(const par::RegionStats& r) { return std::max(0.0, r.busy - r.single); }
double multi_path(const par::RegionStats& r) { return std::max(0.0, r.longest - r.single); }

}  // namespace

double StepProfile::serial() const noexcept {
  double s = outside;
  for (const par::ProfileEntry& e : stages) s += e.stats.single;
  return s;
}

double StepProfile::parallel_work() const noexcept {
  double w = 0.0;
  for (const par::ProfileEntry& e : stages) w += multi_work(e.stats);
  return w;
}

double StepProfile::critical_path() const noexcept {
  double c = serial();
  for (const par::ProfileEntry& e : stages) c += multi_path(e.stats);
  return c;
}

StepProfile profile_steps(Simulation& sim, std::uint64_t steps, std::uint32_t pieces) {
  sim.set_pieces(pieces);
  StepProfile out;
  out.threads = par::max_threads();
  const std::uint64_t builds = sim.rebuilds(), step0 = sim.step_count();
  par::profile_start();
  const auto t0 = std::chrono::steady_clock::now();
  (void)sim.run(steps);
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  par::ProfileReport report = par::profile_stop();
  out.steps = sim.step_count() - step0;
  out.rebuilds = sim.rebuilds() - builds;
  out.pieces = sim.force_pieces();
  out.particles = sim.particles().size();
  const double n = std::max<double>(1.0, static_cast<double>(out.particles));
  out.listed_pairs = static_cast<double>(sim.state().neighbors.pairs.size()) / n;
  out.touching_pairs = static_cast<double>(sim.last_step().contacts) / n;
  out.stages = std::move(report.regions);
  double inside = 0.0;
  for (const par::ProfileEntry& e : out.stages) inside += e.stats.wall;
  out.outside = std::max(0.0, out.wall - inside);
  out.bytes_per_step = step_bytes(sim);
  return out;
}

double step_bytes(const Simulation& sim) {
  const double n = static_cast<double>(sim.particles().size());
  const double listed = static_cast<double>(sim.state().neighbors.pairs.size());
  const double touching = static_cast<double>(sim.last_step().contacts);
  const bool growing = sim.stage() == Stage::kGrowing;
  const bool dashpot = sim.params().damping == DampingModel::kLinearDashpot;
  constexpr double kV = 24.0, kD = 8.0;  // a Vec3d, a double
  // integrate: reads x, v, w, F, T, 1/m, 1/I, R, ref x, ref R; writes x, v, w (and R growing).
  const double integrate = 6 * kV + 4 * kD + 3 * kV + (growing ? 2 * kD : 0.0);
  // forces, per particle: the partners' x, R, v, w (once), the sums read and written.
  const double partners = 3 * kV + kD + (growing ? kD : 0.0) + 2 * 2 * kV;
  // forces, per listed pair: the pair (12 B), its flag (read, write), its history (read,
  // rewritten); per touching pair: r_min (and eta), the force stored.
  const double per_listed = 12.0 + 2.0 + 2 * kV;
  const double per_touching = kD + (dashpot ? kD : 0.0) + kV;
  // finish: sums read and zeroed, R, x, m, wall flag, F and T stored, v and w read and
  // written, 1/m, 1/I, m, I, R target.
  const double finish = 2 * 2 * kV + 3 * kD + kV + 1.0 + 2 * kV + 4 * kV + 5 * kD;
  return n * (integrate + partners + finish) + listed * per_listed + touching * per_touching;
}

Projection project(const StepProfile& one, const StepProfile& cut, int p, const MachineModel& m) {
  const double steps = static_cast<double>(std::max<std::uint64_t>(1, cut.steps));
  double t = cut.serial() / steps;
  for (const par::ProfileEntry& e : cut.stages)
    t += std::max(multi_work(e.stats) / steps / p, multi_path(e.stats) / steps);
  const double bw = std::min(m.bw_core * p, m.bw_socket);
  const double t_bw = cut.serial() / steps + cut.bytes_per_step / bw;
  Projection out;
  out.threads = p;
  out.bandwidth_bound = t_bw > t;
  out.seconds_per_step = std::max(t, t_bw);
  const double t1 = one.wall / static_cast<double>(std::max<std::uint64_t>(1, one.steps));
  out.speedup = out.seconds_per_step > 0.0 ? t1 / out.seconds_per_step : 0.0;
  return out;
}

std::string format_profile(const StepProfile& one, const StepProfile& measured,
                           const std::vector<Projection>& projections, const MachineModel& m) {
  std::ostringstream s;
  s.precision(3);
  const double steps = static_cast<double>(std::max<std::uint64_t>(1, measured.steps));
  const double us = 1e6 / steps;
  const double t1 = one.wall / static_cast<double>(std::max<std::uint64_t>(1, one.steps));
  s << "profile: " << measured.particles << " particles, " << measured.steps << " steps, "
    << measured.rebuilds << " neighbour builds, " << measured.listed_pairs << " listed and "
    << measured.touching_pairs << " touching pairs per particle\n";
  s << "one thread: " << std::fixed << 1e6 * t1 << " us/step\n";
  s << measured.threads << " threads, " << measured.pieces << " pieces: " << measured.wall * us
    << " us/step (" << t1 / (measured.wall / steps) << "x one thread)\n";
  s << "stage                 calls/step  wall us  work us  path us  serial us  pieces/call"
       "  outside us\n";
  for (const par::ProfileEntry& e : measured.stages) {
    const par::RegionStats& r = e.stats;
    s.width(22);
    s << std::left << e.label << std::right;
    s.width(10);
    s << static_cast<double>(r.calls) / steps;
    s.width(9);
    s << r.wall * us;
    s.width(9);
    s << r.busy * us;
    s.width(9);
    s << r.longest * us;
    s.width(11);
    s << r.single * us;
    s.width(13);
    s << (r.calls > 0 ? static_cast<double>(r.pieces) / static_cast<double>(r.calls) : 0.0);
    s.width(12);
    s << std::max(0.0, r.scope - r.wall) * us << "\n";
  }
  s.width(22);
  s << std::left << "outside parallel calls" << std::right;
  s.width(49);
  s << measured.outside * us << "\n";
  const double serial = measured.serial() / steps;
  s << "serial: " << 1e6 * serial << " us/step = " << 100.0 * serial / t1
    << " % of a one-thread step (Amdahl's limit " << (serial > 0 ? t1 / serial : 0.0)
    << "x); critical path " << measured.critical_path() * us << " us/step\n";
  s << "memory traffic (model): " << measured.bytes_per_step / std::max<double>(1, measured.particles)
    << " bytes per particle-step; " << m.bw_core / 1e9 << " GB/s per core, " << m.bw_socket / 1e9
    << " GB/s per socket assumed\n";
  s << "projection (T(p) = max(S + sum_r max(W_r/p, C_r), S + B/BW(p)) from a window cut into p "
       "pieces):\n";
  s << "threads  us/step  speedup  limit\n";
  for (const Projection& p : projections) {
    s.width(7);
    s << p.threads;
    s.width(9);
    s << 1e6 * p.seconds_per_step;
    s.width(8);
    s << p.speedup << "x";
    s << "  " << (p.bandwidth_bound ? "memory bandwidth" : "work / critical path") << "\n";
  }
  return s.str();
}

}  // namespace mgcd::dem
