#include "runner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "comparators.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/io/detect_report.hpp"

namespace mgcd::bench {

namespace {

template <class T>
T median(std::vector<T> v) {
  if (v.empty()) return T{};
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

MethodRun run_mgcd(const std::string& name, Method method, const workloads::Workload& w,
                   int repeats) {
  MethodRun run;
  run.method = name;
  run.threads = par::max_threads();
  auto det = make_detector(method);
  PairList pairs;
  std::vector<PhaseSeconds> warm;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const Status st = det->detect(w.boxes, w.domain, pairs);
    if (!st.ok()) {
      run.status = "refused: " + st.message;
      return run;
    }
    const DetectStats& s = det->stats();
    if (r == 0) {
      run.cold = s.seconds.total;
      run.cold_phases = s.seconds;
    } else {
      run.warm.push_back(s.seconds.total);
      warm.push_back(s.seconds);
    }
  }
  run.warm_phases = warm.empty() ? run.cold_phases : io::median_phases(warm);
  run.pairs = pairs.size();
  run.pair_hash = hash_pairs(pairs);
  run.peak_bytes = det->stats().peak_bytes;
  run.levels = det->stats().levels.size();
  run.note = "warm: detector reused, buffers kept; cold: first call";
  return run;
}

[[maybe_unused]] MethodRun from_timing(ComparatorTiming t) {
  MethodRun run;
  run.method = t.method;
  run.note = t.note;
  run.threads = 1;
  run.cold = t.seconds.front();
  run.warm.assign(t.seconds.begin() + 1, t.seconds.end());
  run.warm_phases.total = run.warm.empty() ? run.cold : median(run.warm);
  run.cold_phases.total = run.cold;
  run.pairs = t.pairs.size();
  run.pair_hash = hash_pairs(t.pairs);
  return run;
}

}  // namespace

double MethodRun::warm_median() const { return warm.empty() ? cold : median(warm); }

std::uint64_t hash_pairs(const PairList& pairs) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t x) {
    for (int b = 0; b < 8; ++b) {
      h ^= (x >> (8 * b)) & 0xff;
      h *= 1099511628211ull;
    }
  };
  for (const Pair& p : pairs) {
    mix(pair_key(p));
    mix(static_cast<std::uint64_t>(static_cast<std::uint8_t>(p.shift[0])) |
        static_cast<std::uint64_t>(static_cast<std::uint8_t>(p.shift[1])) << 8 |
        static_cast<std::uint64_t>(static_cast<std::uint8_t>(p.shift[2])) << 16);
  }
  return h;
}

std::vector<std::string> comparator_names() {
  std::vector<std::string> v;
#if MGCD_BENCH_HAVE_BULLET
  v.push_back("bullet");
#endif
#if MGCD_BENCH_HAVE_CGAL
  v.push_back("cgal");
#endif
  return v;
}

CaseResult run_case(const Case& c, const RunOptions& options) {
  CaseResult result;
  result.info = c;
  const workloads::Workload w = c.make();
  const int threads = c.threads > 0 ? c.threads : options.threads;
  par::ThreadLimit limit(threads);
  for (const std::string& name : options.methods) {
    Method m;
    if (parse_method(name, m)) {
      result.runs.push_back(run_mgcd(name, m, w, options.repeats));
      continue;
    }
#if MGCD_BENCH_HAVE_BULLET
    if (name == "bullet") {
      const double jitter = 1e-3 * (w.domain.hi[0] - w.domain.lo[0]) / std::cbrt(double(c.n) + 1);
      for (auto& t : run_bullet(w.boxes, std::max(1, options.repeats), jitter))
        result.runs.push_back(from_timing(std::move(t)));
      // The incremental pairs are of moved boxes: not comparable, keep only the count.
      result.runs.back().pair_hash = 0;
      continue;
    }
#endif
#if MGCD_BENCH_HAVE_CGAL
    if (name == "cgal") {
      for (auto& t : run_cgal(w.boxes, std::max(1, options.repeats)))
        result.runs.push_back(from_timing(std::move(t)));
      continue;
    }
#endif
    throw std::runtime_error(fmt::format("unknown method '{}'", name));
  }
  // Every method that ran must have found the same pair set.
  const MethodRun* ref = nullptr;
  for (const MethodRun& r : result.runs) {
    if (r.status != "ok" || r.pair_hash == 0) continue;
    if (ref == nullptr) {
      ref = &r;
    } else if (r.pairs != ref->pairs || r.pair_hash != ref->pair_hash) {
      throw std::runtime_error(fmt::format(
          "case '{}' / '{}': {} disagrees with {} ({} pairs vs {}): the benchmark stops",
          c.preset, c.name, r.method, ref->method, r.pairs, ref->pairs));
    }
  }
  return result;
}

}  // namespace mgcd::bench
