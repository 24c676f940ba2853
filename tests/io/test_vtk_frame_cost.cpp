// Development benchmark (not a test): the cost of one ParaView frame of N particles.
//
//   mgcd_vtk_frame_cost N [FRAMES] [--contacts] [DIR]
//
// Builds N monosize spheres (R = 5 mm) in the paper's box with random velocities, steps a few
// times so that every array is non-trivial, then writes FRAMES frames through VtuSeries and
// prints, per frame, the time write_frame() blocks the caller (the snapshot), the time until
// the frame is on disk (flush), and the file's size; then the medians of the steady state.
// (The spheres are still growing, so the contact network, --contacts, is nearly empty.)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../common/dem_scenes.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/vtk_series.hpp"

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s N [FRAMES] [--contacts] [DIR]\n", argv[0]);
    return 2;
  }
  const auto n = static_cast<std::size_t>(std::strtoull(argv[1], nullptr, 10));
  int frames = 3;
  bool contacts = false;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "mgcd-frame-cost";
  for (int a = 2; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--contacts")
      contacts = true;
    else if (std::isdigit(static_cast<unsigned char>(s[0])))
      frames = std::atoi(s.c_str());
    else
      dir = s;
  }
  mgcd::dem::InitialState init = mgcd::testing::moving_monosize_bed(n, 0.005, 1, 2, {-1, 1});
  mgcd::dem::DemParams p;
  p.growing_steps = 100;
  p.total_steps = 1000;
  Clock::time_point t = Clock::now();
  mgcd::dem::Simulation sim(p, std::move(init));
  if (!sim.run(3).ok()) {
    std::fprintf(stderr, "%s\n", sim.status().message.c_str());
    return 1;
  }
  std::printf("N = %zu: set-up %.2f s, %zu touching contacts\n", n, since(t),
              static_cast<std::size_t>(sim.last_step().contacts + sim.last_step().wall_contacts));
  std::filesystem::remove_all(dir);
  mgcd::io::VtuSeries series(dir, sim.box(), mgcd::io::SeriesOptions{.contacts = contacts});
  std::vector<double> call, total;
  for (int f = 0; f < frames; ++f) {
    t = Clock::now();
    series.write_frame(sim);
    call.push_back(since(t));
    series.flush();
    total.push_back(since(t));
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%06d.vtu", f);
    const auto bytes = std::filesystem::file_size(dir / name);
    std::printf(
        "frame %d: write_frame blocks %.4f s, on disk after %.4f s, %.1f MB (%.1f B/particle)\n", f,
        call.back(), total.back(), static_cast<double>(bytes) / 1e6,
        static_cast<double>(bytes) / static_cast<double>(n));
  }
  // The first two frames fill fresh snapshot buffers (page faults); steady state is after.
  if (call.size() > 2) {
    call.erase(call.begin(), call.begin() + 2);
    total.erase(total.begin(), total.begin() + 2);
  }
  std::printf(
      "steady state (frames 2..): write_frame blocks median %.4f s (min %.4f), frame on "
      "disk after median %.4f s (min %.4f)%s\n",
      median(call), *std::min_element(call.begin(), call.end()), median(total),
      *std::min_element(total.begin(), total.end()), contacts ? ", with the contact network" : "");
  std::filesystem::remove_all(dir);
  return 0;
}
