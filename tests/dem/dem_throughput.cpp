// Development benchmark of the DEM engine (not a test): particle-steps per second over timed
// windows of a run, per thread count, with the stage split and a state hash per thread count
// (equal hashes: the thread count did not change the result).
//
//   mgcd_dem_throughput --data data.M --skin 0.005 --windows early:0:5000,late:80000:5000
//   mgcd_dem_throughput --grow 10000 --windows settled:300000:5000
//   mgcd_dem_throughput --data data.M --skin 0.005 --windows late:0:5000 --threads 2 --profile 8,16,64
//   (a stage profile of the window -- serial seconds, critical path, bytes per particle-step --
//   and projections to 8, 16, 64 threads: dem/include/mgcd/dem/step_profile.hpp)
//   (--binning rebin|single, --storage sorted|hash: the multigrid's variant; same results)
//   (--rebuild pair|half: the list's rebuild test, SimulationOptions::rebuild_test; --reorder-every
//   N: SimulationOptions::reorder_every; --margin-quantile Q, --margin-ratio R:
//   SimulationOptions::margins (Q = 0: uniform skin); all change the results)
//
// --data reads the LAMMPS data files of tests/dem/peers/make_states.py (atom_style sphere:
// id type diameter density x y z; Velocities: id vx vy vz wx wy wz). The project's readers
// belong in io; this minimal one only serves the benchmark. The model defaults to the peers'
// settings (linear dashpot e = 0.3, mu = 0.5, dt = 1e-5, no growing stage); --grow N runs the
// paper's protocol instead (hysteretic gamma_n = 0.7, mu_pp = 0, growing 2e4 steps).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/dem/step_profile.hpp"

namespace {

using namespace mgcd::dem;

InitialState read_lammps_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  InitialState s;
  std::string line;
  std::size_t n = 0;
  double zlo = 0.0;
  enum { kHeader, kAtoms, kVelocities } section = kHeader;
  std::vector<std::size_t> slot_of_id;
  while (std::getline(in, line)) {
    if (line.find("atoms") != std::string::npos && section == kHeader) {
      n = std::stoul(line);
      s.position.resize(n);
      s.radius.resize(n);
      s.velocity.assign(n, Vec3d::Zero());
      s.omega.assign(n, Vec3d::Zero());
      s.species.resize(n);
      s.id.resize(n);
      slot_of_id.assign(n + 1, 0);
    } else if (line.find("xlo xhi") != std::string::npos) {
      std::istringstream(line) >> zlo >> s.box.lx;
    } else if (line.find("ylo yhi") != std::string::npos) {
      double lo;
      std::istringstream(line) >> lo >> s.box.ly;
    } else if (line.find("zlo zhi") != std::string::npos) {
      std::istringstream(line) >> zlo >> s.box.height;
    } else if (line.rfind("Atoms", 0) == 0) {
      section = kAtoms;
      std::size_t k = 0;
      while (k < n && std::getline(in, line)) {
        if (line.empty()) continue;
        std::istringstream l(line);
        std::uint64_t id;
        int type;
        double diameter, density, x, y, z;
        l >> id >> type >> diameter >> density >> x >> y >> z;
        s.id[k] = id;
        s.species[k] = static_cast<std::uint32_t>(type - 1);
        s.radius[k] = 0.5 * diameter;
        s.position[k] = Vec3d(x, y, z);
        slot_of_id.at(id) = k;
        ++k;
      }
    } else if (line.rfind("Velocities", 0) == 0) {
      section = kVelocities;
      std::size_t k = 0;
      while (k < n && std::getline(in, line)) {
        if (line.empty()) continue;
        std::istringstream l(line);
        std::uint64_t id;
        double vx, vy, vz, wx, wy, wz;
        l >> id >> vx >> vy >> vz >> wx >> wy >> wz;
        const std::size_t slot = slot_of_id.at(id);
        s.velocity[slot] = Vec3d(vx, vy, vz);
        s.omega[slot] = Vec3d(wx, wy, wz);
        ++k;
      }
    }
  }
  if (n == 0) throw std::runtime_error(path + ": no atoms");
  return s;
}

// Raw dump of a SimulationState, to skip the settling between benchmark experiments. Same
// build, same machine only (no versioning, no checksum: io owns the real checkpoints).
template <class T>
void put(std::ofstream& o, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  o.write(reinterpret_cast<const char*>(&n), sizeof n);
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void get(std::ifstream& i, std::vector<T>& v) {
  std::uint64_t n = 0;
  i.read(reinterpret_cast<char*>(&n), sizeof n);
  v.resize(n);
  i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class F>
void each_array(SimulationState& s, F&& f) {
  ParticleStore& p = s.particles;
  f(p.position);
  f(p.velocity);
  f(p.omega);
  f(p.force);
  f(p.torque);
  f(p.radius);
  f(p.inv_mass);
  f(p.inv_inertia);
  f(p.target_radius);
  f(p.mass);
  f(p.inertia);
  f(p.id);
  f(p.species);
  f(s.neighbors.pairs);
  f(s.neighbors.history);
  f(s.neighbors.ref_position);
  f(s.neighbors.ref_radius);
  f(s.wall_history);
}
void save_state(const std::string& path, SimulationState s) {
  std::ofstream o(path, std::ios::binary);
  o.write(reinterpret_cast<const char*>(&s.step), sizeof s.step);
  o.write(reinterpret_cast<const char*>(&s.box), sizeof s.box);
  o.write(reinterpret_cast<const char*>(&s.neighbors.builds), sizeof s.neighbors.builds);
  each_array(s, [&](auto& v) { put(o, v); });
}
SimulationState load_state(const std::string& path) {
  std::ifstream i(path, std::ios::binary);
  if (!i) throw std::runtime_error("cannot open " + path);
  SimulationState s;
  i.read(reinterpret_cast<char*>(&s.step), sizeof s.step);
  i.read(reinterpret_cast<char*>(&s.box), sizeof s.box);
  i.read(reinterpret_cast<char*>(&s.neighbors.builds), sizeof s.neighbors.builds);
  each_array(s, [&](auto& v) { get(i, v); });
  if (!i) throw std::runtime_error(path + ": truncated");
  return s;
}

struct Window {
  std::string name;
  std::uint64_t start = 0, steps = 0;
};

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, c)) out.push_back(x);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data, save, load;
  std::size_t grow = 0;
  bool morton = false;
  std::vector<int> threads = {1, 2};
  std::vector<Window> windows = {{"early", 0, 5000}};
  std::vector<int> profile;  // --profile P,...: a stage profile and projections to P threads
  DemParams p;
  SimulationOptions options;
  p.damping = DampingModel::kLinearDashpot;
  p.restitution = 0.3;
  p.mu_pp = p.mu_wall = 0.5;
  p.growing_steps = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    auto val = [&]() -> std::string {
      if (a + 1 >= argc) throw std::runtime_error(k + " needs a value");
      return argv[++a];
    };
    if (k == "--data")
      data = val();
    else if (k == "--save")
      save = val();
    else if (k == "--load")
      load = val();
    else if (k == "--morton-experiment")
      morton = true;
    else if (k == "--binning") {
      const std::string b = val();
      if (b != "rebin" && b != "single") throw std::runtime_error("--binning rebin|single");
      options.binning =
          b == "rebin" ? mgcd::MultigridBinning::kRebin : mgcd::MultigridBinning::kSingleInsert;
    } else if (k == "--storage") {
      const std::string b = val();
      if (b != "sorted" && b != "hash") throw std::runtime_error("--storage sorted|hash");
      options.detector.storage =
          b == "hash" ? mgcd::CellStorage::kHash : mgcd::CellStorage::kSorted;
    } else if (k == "--rebuild") {
      const std::string b = val();
      if (b != "pair" && b != "half") throw std::runtime_error("--rebuild pair|half");
      options.rebuild_test = b == "half" ? RebuildTest::kHalfSkin : RebuildTest::kTwoLargest;
    } else if (k == "--margin-quantile")
      options.margins.quantile = std::stod(val());
    else if (k == "--margin-ratio")
      options.margins.max_ratio = std::stod(val());
    else if (k == "--reorder-every")
      options.reorder_every = static_cast<std::uint32_t>(std::stoul(val()));
    else if (k == "--grow")
      grow = std::stoul(val());
    else if (k == "--skin")
      p.skin = std::stod(val());
    else if (k == "--mu")
      p.mu_pp = p.mu_wall = std::stod(val());
    else if (k == "--dt")
      p.dt = std::stod(val());
    else if (k == "--threads") {
      threads.clear();
      for (const auto& t : split(val(), ',')) threads.push_back(std::stoi(t));
    } else if (k == "--profile") {
      for (const auto& t : split(val(), ',')) profile.push_back(std::stoi(t));
    } else if (k == "--windows") {
      windows.clear();
      for (const auto& w : split(val(), ',')) {
        const auto f = split(w, ':');
        if (f.size() != 3) throw std::runtime_error("window is name:start:steps");
        windows.push_back({f[0], std::stoull(f[1]), std::stoull(f[2])});
      }
    } else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  InitialState init;
  if (grow > 0) p = DemParams{};  // the paper's protocol and model
  p.total_steps = 1u << 31;
  if (!data.empty()) {
    init = read_lammps_data(data);
  } else if (grow > 0) {
    init = make_growing_state(std::vector<double>(grow, 0.05), 1);
  } else if (load.empty()) {
    std::cerr << "give --data FILE, --grow N or --load FILE\n";
    return 2;
  }
  SimulationState loaded;
  if (!load.empty()) loaded = load_state(load);
  if (morton) {  // experiment: spatial order, list rebuilt from scratch (histories dropped)
    ParticleStore& ps = loaded.particles;
    std::vector<std::uint32_t> order(ps.size());
    std::vector<std::uint64_t> key(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      order[i] = static_cast<std::uint32_t>(i);
      std::uint64_t k = 0;
      const auto c = [&](int a) {
        return static_cast<std::uint64_t>(std::max(0.0, ps.position[i][a] / 0.1)) & 1023;
      };
      for (int b = 9; b >= 0; --b)
        k = (k << 3) | (((c(2) >> b) & 1) << 2) | (((c(1) >> b) & 1) << 1) | ((c(0) >> b) & 1);
      key[i] = k;
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    ps.permute(order);
    loaded.neighbors = NeighborState{};
    loaded.neighbors.ref_position.assign(ps.size(), Vec3d::Zero());
    loaded.neighbors.ref_radius.assign(ps.size(), 0.0);
    loaded.wall_history.assign(ps.size(), Vec3d::Zero());
  }
  Simulation sim =
      load.empty() ? Simulation(p, init, options) : Simulation(p, std::move(loaded), options);
  for (const std::string& w : sim.warnings()) std::cerr << "warning: " << w << "\n";
  const double n = static_cast<double>(sim.particles().size());
  std::printf(
      "window,threads,n,steps,seconds,cpu_seconds,Mps_per_s,detect_s,forces_s,gather_s,integrate_s,"
      "rebuilds,listed_per_particle,contacts_per_particle,ke_trans_J,hash,candidates_per_"
      "particle\n");
  for (const Window& w : windows) {
    if (w.start < sim.step_count()) throw std::runtime_error("windows must be in order");
    const RunStatus st = sim.run(w.start - sim.step_count());
    if (!st.ok()) {
      std::cerr << st.message << "\n";
      return 1;
    }
    const SimulationState at = sim.state();
    SimulationState after;
    for (int t : threads) {
      mgcd::par::ThreadLimit limit(t);
      Simulation run(p, at, options);
      const std::uint64_t b0 = run.rebuilds();
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      const RunStatus rs = run.run(w.steps);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      if (!rs.ok()) {
        std::cerr << rs.message << "\n";
        return 1;
      }
      const StageSeconds& s = run.seconds();
      const StepStats& l = run.last_step();
      std::printf(
          "%s,%d,%.0f,%llu,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%llu,%.3f,%.3f,%.9g,%016llx,%.3f\n",
          w.name.c_str(), t, n, static_cast<unsigned long long>(w.steps), sec, cpu,
          n * static_cast<double>(w.steps) / sec / 1e6, s.detect, s.forces, s.gather, s.integrate,
          static_cast<unsigned long long>(run.rebuilds() - b0),
          static_cast<double>(l.listed_pairs) / n, static_cast<double>(l.contacts) / n,
          l.kinetic_translational, static_cast<unsigned long long>(state_hash(run.state())),
          static_cast<double>(run.state().neighbors.detector_pairs) / n);
      std::fflush(stdout);
      after = run.state();
    }
    if (!profile.empty()) {
      // One thread, one piece; the last --threads count with one piece per thread; then that thread
      // count with the window cut into P pieces for each projection (same state every time).
      auto window = [&](int t, std::uint32_t pieces) {
        mgcd::par::ThreadLimit limit(t);
        Simulation run(p, at, options);
        return profile_steps(run, w.steps, pieces);
      };
      const StepProfile one = window(1, 1);
      const StepProfile measured =
          window(threads.back(), static_cast<std::uint32_t>(threads.back()));
      std::vector<Projection> projections;
      for (int q : profile)
        projections.push_back(project(one, window(threads.back(), static_cast<std::uint32_t>(q)), q));
      std::printf("%s", format_profile(one, measured, projections).c_str());
    }
    sim = Simulation(p, std::move(after), options);
  }
  if (!save.empty()) save_state(save, sim.state());
  return 0;
}
