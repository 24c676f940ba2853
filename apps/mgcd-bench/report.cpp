#include "report.hpp"

#include <cstdio>
#include <sstream>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "mgcd/io/atomic_file.hpp"

namespace mgcd::bench {

namespace {

double ns_per(double seconds, std::size_t n) { return n ? seconds * 1e9 / double(n) : 0.0; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void write_results(const std::filesystem::path& dir, const std::vector<CaseResult>& results,
                   const RunContext& ctx, bool force) {
  std::filesystem::create_directories(dir);
  std::ostringstream csv;
  csv << "preset,case,series,x,n,n_big,n_small,size_ratio,density,threads,method,status,pairs,"
         "cold_ns_per_obj,warm_ns_per_obj,warm_min_ns_per_obj,warm_max_ns_per_obj,"
         "bin_ns_per_obj,scan_ns_per_obj,merge_ns_per_obj,bytes_per_obj,levels,note\n";
  nlohmann::json doc;
  doc["version"] = ctx.version;
  doc["hardware_threads"] = ctx.hardware_threads;
  doc["repeats"] = ctx.repeats;
  doc["command"] = ctx.command;
  doc["timing"] = "seconds per call; warm = median of calls 2..repeats on one detector object "
                  "(buffers reused), cold = its first call";
  nlohmann::json rows = nlohmann::json::array();
  for (const CaseResult& r : results) {
    const Case& c = r.info;
    for (const MethodRun& m : r.runs) {
      double wmin = m.cold, wmax = m.cold;
      if (!m.warm.empty()) {
        wmin = *std::min_element(m.warm.begin(), m.warm.end());
        wmax = *std::max_element(m.warm.begin(), m.warm.end());
      }
      const bool ok = m.status == "ok";
      csv << fmt::format("{},{},{},{},{},{},{},{},{:.6g},{},{},{},{},{:.2f},{:.2f},{:.2f},{:.2f},"
                         "{:.2f},{:.2f},{:.2f},{:.1f},{},{}\n",
                         c.preset, csv_field(c.name), csv_field(c.series), c.x, c.n, c.n_big,
                         c.n_small, c.size_ratio, c.density, m.threads, m.method,
                         csv_field(m.status), m.pairs, ok ? ns_per(m.cold, c.n) : 0.0,
                         ok ? ns_per(m.warm_median(), c.n) : 0.0, ok ? ns_per(wmin, c.n) : 0.0,
                         ok ? ns_per(wmax, c.n) : 0.0, ns_per(m.warm_phases.bin, c.n),
                         ns_per(m.warm_phases.scan, c.n), ns_per(m.warm_phases.merge, c.n),
                         c.n ? double(m.peak_bytes) / double(c.n) : 0.0, m.levels,
                         csv_field(m.note));
      nlohmann::json j;
      j["preset"] = c.preset;
      j["case"] = c.name;
      j["series"] = c.series;
      j["x"] = c.x;
      j["n"] = c.n;
      j["n_big"] = c.n_big;
      j["n_small"] = c.n_small;
      j["size_ratio"] = c.size_ratio;
      j["density"] = c.density;
      j["threads"] = m.threads;
      j["method"] = m.method;
      j["status"] = m.status;
      j["note"] = m.note;
      j["pairs"] = m.pairs;
      j["seconds"] = {{"cold", m.cold}, {"warm_median", m.warm_median()}, {"warm", m.warm}};
      j["warm_phases"] = {{"validate", m.warm_phases.validate}, {"bin", m.warm_phases.bin},
                          {"scan", m.warm_phases.scan}, {"merge", m.warm_phases.merge},
                          {"total", m.warm_phases.total}};
      j["cold_phases"] = {{"validate", m.cold_phases.validate}, {"bin", m.cold_phases.bin},
                          {"scan", m.cold_phases.scan}, {"merge", m.cold_phases.merge},
                          {"total", m.cold_phases.total}};
      j["peak_bytes"] = m.peak_bytes;
      j["levels"] = m.levels;
      rows.push_back(std::move(j));
    }
  }
  doc["results"] = std::move(rows);
  io::AtomicFile a(dir / "bench.csv", force);
  io::AtomicFile b(dir / "bench.json", force);
  a.write(csv.str());
  b.write(doc.dump(1) + "\n");
  a.finish();
  b.finish();
  a.commit();
  b.commit();
}

void print_case(const CaseResult& r) {
  std::fprintf(stderr, "%s / %s (n=%zu)\n", r.info.preset.c_str(), r.info.name.c_str(), r.info.n);
  for (const MethodRun& m : r.runs) {
    if (m.status != "ok") {
      std::fprintf(stderr, "  %-24s %s\n", m.method.c_str(), m.status.c_str());
      continue;
    }
    std::fprintf(stderr, "  %-24s warm %9.1f  cold %9.1f ns/obj   pairs %zu   %.0f B/obj\n",
                 m.method.c_str(), ns_per(m.warm_median(), r.info.n), ns_per(m.cold, r.info.n),
                 m.pairs, r.info.n ? double(m.peak_bytes) / double(r.info.n) : 0.0);
  }
}

}  // namespace mgcd::bench
