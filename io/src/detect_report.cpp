#include "mgcd/io/detect_report.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

namespace mgcd::io {
namespace {
// ordered_json: keys stay in the order the document is written (the order of the header doc).
using json = nlohmann::ordered_json;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

json phases_json(const PhaseSeconds& s) {
  return json{{"validate", s.validate},
              {"bin", s.bin},
              {"scan", s.scan},
              {"merge", s.merge},
              {"total", s.total}};
}

json vec_json(const Vec3& v) { return json::array({v[0], v[1], v[2]}); }

json per_object(double seconds, std::size_t n) {
  return n == 0 ? json(nullptr) : json(seconds * 1e9 / static_cast<double>(n));
}
}  // namespace

PhaseSeconds median_phases(std::span<const PhaseSeconds> runs) {
  auto field = [&](double PhaseSeconds::*member) {
    std::vector<double> v;
    v.reserve(runs.size());
    for (const PhaseSeconds& r : runs) v.push_back(r.*member);
    return median(std::move(v));
  };
  PhaseSeconds m;
  m.validate = field(&PhaseSeconds::validate);
  m.bin = field(&PhaseSeconds::bin);
  m.scan = field(&PhaseSeconds::scan);
  m.merge = field(&PhaseSeconds::merge);
  m.total = field(&PhaseSeconds::total);
  return m;
}

std::string detect_stats_json(const DetectStats& stats, const DetectRunInfo& run) {
  json levels = json::array();
  for (const LevelStats& l : stats.levels)
    levels.push_back(json{{"cell_size", l.cell_size},
                          {"cell_edge", vec_json(l.cell_edge)},
                          {"native", l.native},
                          {"target", l.target},
                          {"native_cells", l.native_cells},
                          {"target_cells", l.target_cells},
                          {"entries", l.entries},
                          {"pairs", l.pairs}});
  const json periodic =
      json::array({run.domain.periodic[0], run.domain.periodic[1], run.domain.periodic[2]});
  json doc{
      {"version", run.version},
      {"input", run.input},
      {"output", run.output},
      {"n", stats.n},
      {"pairs", stats.pairs},
      {"candidates", stats.candidates},
      {"method", stats.method},
      {"storage", run.storage},
      {"threads", run.threads},
      {"repeat", run.repeat},
      {"domain", json{{"lo", vec_json(run.domain.lo)},
                      {"hi", vec_json(run.domain.hi)},
                      {"periodic", periodic}}},
      {"levels", levels},
      {"seconds", json{{"cold", phases_json(run.cold)},
                       {"warm", run.warm ? phases_json(*run.warm) : json(nullptr)}}},
      {"ns_per_object",
       json{{"cold", per_object(run.cold.total, stats.n)},
            {"warm", run.warm ? per_object(run.warm->total, stats.n) : json(nullptr)}}},
      {"peak_bytes", stats.peak_bytes},
      {"bytes_per_object",
       stats.n == 0 ? json(nullptr)
                    : json(static_cast<double>(stats.peak_bytes) / static_cast<double>(stats.n))},
  };
  return doc.dump(2) + "\n";
}

std::string detect_summary(const DetectStats& stats, const DetectRunInfo& run) {
  const bool warm = run.warm.has_value();
  const double t = warm ? run.warm->total : run.cold.total;
  const double ns = stats.n == 0 ? 0.0 : t * 1e9 / static_cast<double>(stats.n);
  char buf[512];
  if (warm) {
    std::snprintf(buf, sizeof buf,
                  "%zu boxes, %zu pairs, method %s, %d thread%s: warm %.4g s (%.1f ns/object, "
                  "median of %d), cold %.4g s",
                  stats.n, stats.pairs, stats.method.c_str(), run.threads,
                  run.threads == 1 ? "" : "s", t, ns, run.repeat - 1, run.cold.total);
  } else {
    std::snprintf(buf, sizeof buf,
                  "%zu boxes, %zu pairs, method %s, %d thread%s: cold %.4g s (%.1f ns/object)",
                  stats.n, stats.pairs, stats.method.c_str(), run.threads,
                  run.threads == 1 ? "" : "s", t, ns);
  }
  return buf;
}

}  // namespace mgcd::io
