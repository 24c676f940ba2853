#include "cases.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace mgcd::bench {

namespace wl = mgcd::workloads;

namespace {

constexpr std::uint64_t kSeed = 20070312;

// Boxes rounded outward to float precision: the comparators (Bullet's Dbvt is single
// precision) then see exactly the same boxes as mgcd, so pair sets can be compared exactly.
wl::Workload float_exact(wl::Workload w) {
  for (auto& b : w.boxes)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = static_cast<double>(static_cast<float>(b.lo[k]));
      b.hi[k] = static_cast<double>(static_cast<float>(b.hi[k]));
      if (b.hi[k] < b.lo[k]) b.hi[k] = b.lo[k];
    }
  return w;
}

// A case of N_b cubes of side w_b and N_s of side w_s scattered at density rho.
Case bimodal_case(std::string preset, std::string series, std::string name, double x,
                  std::size_t nb, double wb, std::size_t ns, double ws, double rho) {
  Case c;
  c.preset = std::move(preset);
  c.series = std::move(series);
  c.name = std::move(name);
  c.x = x;
  c.n = nb + ns;
  c.n_big = nb;
  c.n_small = ns;
  c.size_ratio = wb / ws;
  c.density = rho;
  c.make = [=] { return float_exact(wl::scatter(wl::bimodal(nb, wb, ns, ws), rho, kSeed)); };
  return c;
}

std::string count(double n) {
  const int e = static_cast<int>(std::floor(std::log10(n) + 1e-9));
  const double m = n / std::pow(10.0, e);
  return std::fabs(m - 1.0) < 1e-9 ? fmt::format("1e{}", e) : fmt::format("{:g}e{}", m, e);
}

// Fig. 3: N_b = 1e4 big cubes (W_b = 10) at density rho_b, N_s small cubes (W_s = 1) added
// in the same domain (so rho_s = N_s W_s^3 / L^3 grows with N_s).
void fig3(std::vector<Case>& out, const PresetLimits& lim) {
  const std::size_t nb = 10'000;
  const double wb = 10.0, ws = 1.0;
  const std::vector<double> ns_all = lim.quick ? std::vector<double>{1e4, 1e5}
                                               : std::vector<double>{1e4, 3e4, 1e5, 3e5, 1e6, 3e6, 1e7};
  for (double rho_b : {0.1, 0.01}) {
    const double volume = static_cast<double>(nb) * wb * wb * wb / rho_b;  // L^3
    for (double ns_d : ns_all) {
      const auto ns = static_cast<std::size_t>(ns_d);
      if (nb + ns > lim.max_n) continue;
      const double rho = (static_cast<double>(nb) * wb * wb * wb + ns_d * ws * ws * ws) / volume;
      const std::string series = fmt::format("rho_b={}", rho_b);
      out.push_back(bimodal_case("fig3", series, fmt::format("{} N_s={}", series, count(ns_d)),
                                 ns_d, nb, wb, ns, ws, rho));
    }
  }
}

// Fig. 4: N_b = 1e4, W_b = 10, total density 0.1, N_s * W_s^3 = N_b * W_b^3 fixed.
void fig4(std::vector<Case>& out, const PresetLimits& lim) {
  const std::size_t nb = 10'000;
  const double wb = 10.0, rho = 0.1;
  const std::vector<double> ws_all = lim.quick ? std::vector<double>{5.0, 10.0}
                                               : std::vector<double>{1.0, 1.25, 1.6, 2.0, 2.5, 3.2,
                                                                     4.0, 5.0, 6.3, 8.0, 10.0};
  for (double ws : ws_all) {
    const auto ns = static_cast<std::size_t>(std::llround(1e7 / (ws * ws * ws)));
    if (nb + ns > lim.max_n) continue;
    out.push_back(bimodal_case("fig4", "rho=0.1", fmt::format("W_s={} N_s={}", ws, ns), ws, nb,
                               wb, ns, ws, rho));
  }
}

// Scaling: monosize, and bimodal (ratio 10, equal volume in both sizes), N = 1e3 .. 1e7.
void scaling(std::vector<Case>& out, const PresetLimits& lim) {
  const std::vector<double> ns = lim.quick ? std::vector<double>{1e3, 1e4}
                                           : std::vector<double>{1e3, 1e4, 1e5, 1e6, 1e7};
  for (double nd : ns) {
    const auto n = static_cast<std::size_t>(nd);
    if (n > lim.max_n) continue;
    Case m;
    m.preset = "scaling";
    m.series = "monosize";
    m.name = fmt::format("monosize N={}", count(nd));
    m.x = nd;
    m.n = n;
    m.density = 0.1;
    m.make = [=] { return float_exact(wl::scatter(wl::monosize(n, 1.0), 0.1, kSeed)); };
    out.push_back(m);
    Case b = m;
    b.series = "bimodal ratio 10";
    b.name = fmt::format("bimodal N={}", count(nd));
    b.n_big = std::max<std::size_t>(1, n / 1001);
    b.n_small = n - b.n_big;
    b.size_ratio = 10.0;
    const std::size_t nb = b.n_big, nsm = b.n_small;
    b.make = [=] { return float_exact(wl::scatter(wl::bimodal(nb, 10.0, nsm, 1.0), 0.1, kSeed)); };
    out.push_back(b);
  }
}

// Size ratio: truncated power law n(s) ~ s^-3 on [1, ratio], N = 1e6, density 0.1.
void ratio(std::vector<Case>& out, const PresetLimits& lim) {
  const std::size_t n = std::min<std::size_t>(lim.quick ? 20'000 : 1'000'000, lim.max_n);
  const std::vector<double> ratios = lim.quick ? std::vector<double>{1, 10}
                                               : std::vector<double>{1, 2, 5, 10, 20, 50, 100,
                                                                     200, 500, 1000};
  for (double r : ratios) {
    Case c;
    c.preset = "ratio";
    c.series = "power law s^-3";
    c.name = fmt::format("ratio={} N={}", r, count(static_cast<double>(n)));
    c.x = r;
    c.n = n;
    c.size_ratio = r;
    c.density = 0.1;
    c.make = [=] {
      return float_exact(wl::scatter(
          r > 1.0 ? wl::power_law(n, 1.0, r, 3.0, kSeed) : wl::monosize(n, 1.0), 0.1, kSeed));
    };
    out.push_back(std::move(c));
  }
}

// Threads: monosize and the Fig. 3 mix at N = 1e6, 1 .. max_threads.
void threads(std::vector<Case>& out, const PresetLimits& lim) {
  const std::size_t n = std::min<std::size_t>(lim.quick ? 20'000 : 1'000'000, lim.max_n);
  for (int t = 1; t <= std::max(1, lim.max_threads); ++t) {
    Case m;
    m.preset = "threads";
    m.series = "monosize";
    m.name = fmt::format("monosize N={} threads={}", count(static_cast<double>(n)), t);
    m.x = t;
    m.n = n;
    m.density = 0.1;
    m.threads = t;
    m.make = [=] { return float_exact(wl::scatter(wl::monosize(n, 1.0), 0.1, kSeed)); };
    out.push_back(m);
    Case b = m;
    b.series = "fig3 mix";
    b.name = fmt::format("fig3 mix N={} threads={}", count(static_cast<double>(n)), t);
    b.n_big = n / 100;
    b.n_small = n - b.n_big;
    b.size_ratio = 10.0;
    const std::size_t nb = b.n_big, nsm = b.n_small;
    const double rho = (static_cast<double>(nb) * 1000.0 + static_cast<double>(nsm)) /
                       (static_cast<double>(nb) * 1000.0 / 0.1);
    b.density = rho;
    b.make = [=] { return float_exact(wl::scatter(wl::bimodal(nb, 10.0, nsm, 1.0), rho, kSeed)); };
    out.push_back(b);
  }
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"fig3", "fig4", "scaling", "ratio", "threads"};
  return names;
}

std::vector<Case> make_cases(const std::string& preset, const PresetLimits& lim) {
  std::vector<Case> out;
  if (preset == "fig3")
    fig3(out, lim);
  else if (preset == "fig4")
    fig4(out, lim);
  else if (preset == "scaling")
    scaling(out, lim);
  else if (preset == "ratio")
    ratio(out, lim);
  else if (preset == "threads")
    threads(out, lim);
  else
    throw std::invalid_argument(fmt::format("unknown preset '{}'", preset));
  return out;
}

}  // namespace mgcd::bench
