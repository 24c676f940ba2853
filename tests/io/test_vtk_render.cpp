// The ParaView check (ctest label "paraview"): writes a tiny series with mgcd::io::VtuSeries,
// renders it with apps/paraview/render_run.py under `xvfb-run -a pvbatch` and checks that the
// PNG exists and shows something (not one flat colour).
//
//   mgcd_paraview_render_check RENDER_SCRIPT [WORK_DIR]
//
// Exit codes: 0 passed; 1 failed; 77 skipped (no pvbatch on PATH, no ParaView Python modules,
// or neither xvfb-run nor a display), which ctest reports as skipped (SKIP_RETURN_CODE).
// pvbatch runs with PYTHONPATH unset, except that ParaView's modules unpacked by
// `.ci/install-deps --paraview` (MGCD_PARAVIEW_PYTHONPATH, compiled-in default, or the
// environment variable of that name) are put on it when present. xvfb-run's X server sometimes
// fails to come up (both tries of one clean-clone CI run at 0504bb0 met "bad X server
// connection"), so a failed render is retried, up to kAttempts in all, with a pause between, and
// the X server's messages are shown.

#include <unistd.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/vtk_series.hpp"

#ifndef MGCD_PARAVIEW_PYTHONPATH
#define MGCD_PARAVIEW_PYTHONPATH ""
#endif

namespace {
namespace fs = std::filesystem;

constexpr int kPass = 0, kFail = 1, kSkip = 77;
// Renders tried before the check fails (xvfb-run's X server does not always come up).
constexpr int kAttempts = 4;

// `name` on PATH, or "" .
std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Two layers of spheres (two species, two radii) on the wall of a small periodic box, a few
// steps apart: three frames.
void write_series(const fs::path& dir) {
  mgcd::dem::InitialState s;
  s.box = {0.2, 0.2, 0.3};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      s.position.emplace_back((i + 0.5) * 0.04, (j + 0.5) * 0.04, 0.02);
      s.radius.push_back(0.019);
      s.species.push_back(0);
      s.position.emplace_back((i + 0.5) * 0.04, (j + 0.5) * 0.04, 0.06);
      s.radius.push_back(0.009);
      s.species.push_back(1);
    }
  mgcd::dem::DemParams p;
  p.growing_steps = 0;
  p.total_steps = 1000;
  mgcd::dem::Simulation sim(p, std::move(s));
  mgcd::io::VtuSeries series(dir, sim.box(), mgcd::io::SeriesOptions{.contacts = true});
  for (int f = 0; f < 3; ++f) {
    series.write_frame(sim);
    if (!sim.run(50).ok()) throw std::runtime_error(sim.status().message);
  }
  series.flush();
}

// "" when `png` looks rendered: a real image, more than one colour, and a good share of its
// pixels differ from the background (the corner pixel).
std::string check_png(const fs::path& png) {
  if (!fs::exists(png)) return "no PNG was written";
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(png.c_str())) return "the PNG cannot be read";
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  auto* px = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
  if (px == nullptr || dims[0] < 16 || dims[1] < 16) return "the PNG is empty";
  const int comps = px->GetNumberOfComponents();
  const std::size_t n = static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]);
  const unsigned char* d = px->GetPointer(0);
  auto colour = [&](std::size_t k) {
    unsigned v = 0;
    for (int c = 0; c < std::min(comps, 3); ++c) v = (v << 8) | d[k * comps + c];
    return v;
  };
  const unsigned background = colour(0);
  std::set<unsigned> colours;
  std::size_t drawn = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const unsigned c = colour(k);
    drawn += c != background;
    if (colours.size() < 1000) colours.insert(c);
  }
  std::printf("render check: %dx%d PNG, %zu of %zu pixels drawn, %zu+ colours\n", dims[0], dims[1],
              drawn, n, colours.size());
  if (colours.size() < 8) return "the PNG is blank (fewer than 8 colours)";
  if (drawn < n / 100) return "the PNG is nearly blank (under 1% of its pixels drawn)";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s RENDER_SCRIPT [WORK_DIR]\n", argv[0]);
    return kFail;
  }
  const fs::path script = fs::absolute(argv[1]);
  const std::string pvbatch = on_path("pvbatch");
  if (pvbatch.empty()) {
    std::printf(
        "SKIPPED: pvbatch is not on PATH (install ParaView: .ci/install-deps --paraview)\n");
    return kSkip;
  }
  const std::string xvfb = on_path("xvfb-run");
  if (xvfb.empty() && std::getenv("DISPLAY") == nullptr) {
    std::printf("SKIPPED: neither xvfb-run nor a display (install xvfb)\n");
    return kSkip;
  }
  std::string pythonpath = MGCD_PARAVIEW_PYTHONPATH;
  if (const char* env = std::getenv("MGCD_PARAVIEW_PYTHONPATH")) pythonpath = env;
  if (!pythonpath.empty() && !fs::exists(fs::path(pythonpath) / "paraview" / "simple.py"))
    pythonpath.clear();

  const fs::path work =
      argc > 2 ? fs::path(argv[2]) : fs::temp_directory_path() / "mgcd-paraview-check";
  std::error_code ec;
  fs::remove_all(work, ec);
  fs::create_directories(work);
  const fs::path run = work / "run", png = work / "render.png", log = work / "pvbatch.log";
  try {
    write_series(run);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAILED: writing the series: %s\n", e.what());
    return kFail;
  }

  std::string cmd = "env -u PYTHONPATH ";
  if (!pythonpath.empty()) cmd += "PYTHONPATH=" + quote(pythonpath) + " ";
  // xvfb-run -e: the X server's own messages, which xvfb-run otherwise discards (when it fails to
  // start, pvbatch only says "bad X server connection").
  const fs::path xlog = work / "xvfb.log";
  if (!xvfb.empty()) cmd += quote(xvfb) + " -a -e " + quote(xlog.string()) + " ";
  cmd += quote(pvbatch) + " " + quote(script.string()) + " " + quote(run.string()) + " " +
         quote(png.string()) + " > " + quote(log.string()) + " 2>&1";
  std::printf("render check: %s\n", cmd.c_str());
  std::string problem;
  for (int attempt = 1; attempt <= kAttempts; ++attempt) {
    if (attempt > 1) std::this_thread::sleep_for(std::chrono::seconds(2 * (attempt - 1)));
    fs::remove(png, ec);
    fs::remove(xlog, ec);
    const int rc = std::system(cmd.c_str());
    const std::string out = slurp(log);
    std::printf("--- pvbatch output (attempt %d, status %d) ---\n%s---\n", attempt, rc,
                out.c_str());
    if (rc != 0 && fs::exists(xlog))
      std::printf("--- X server (xvfb-run -e) ---\n%s---\n", slurp(xlog).c_str());
    if (out.find("No module named 'paraview'") != std::string::npos) {
      std::printf(
          "SKIPPED: pvbatch has no ParaView Python modules (install python3-paraview, "
          "or .ci/install-deps --paraview beside libvtk9-dev)\n");
      return kSkip;
    }
    problem = rc == 0 ? check_png(png) : "pvbatch failed (status " + std::to_string(rc) + ")";
    if (problem.empty()) {
      std::printf("PASSED: %s\n", png.c_str());
      return kPass;
    }
    std::printf("attempt %d: %s\n", attempt, problem.c_str());
  }
  std::fprintf(stderr, "FAILED: %s\n", problem.c_str());
  return kFail;
}
