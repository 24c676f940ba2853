// Google Benchmark micro-benchmarks of the detector's kernels: cell build (keys, radix sort,
// slot gather), the half-stencil pair scan, the cross scan of a level against finer targets,
// the pair merge (concatenation and radix sort), and whole detections for reference.
// Single-threaded unless --threads is given through MGCD_THREADS. Internal headers of core are
// included on purpose: these are the kernels, not the public API.
//
//   mgcd-bench-kernels --benchmark_filter=Scan --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "grid/cell_grid.hpp"
#include "grid/grid_geometry.hpp"
#include "grid/level_scans.hpp"
#include "grid/pair_sink.hpp"
#include "mgcd/core/detector.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/radix_sort.hpp"
#include "mgcd/core/workloads.hpp"

namespace {

using namespace mgcd;
namespace wl = mgcd::workloads;

int threads_from_env() {
  const char* t = std::getenv("MGCD_THREADS");
  return t ? std::atoi(t) : 1;
}

// Monosize unit cubes at density 0.1 and their one-level geometry.
struct Mono {
  wl::Workload w;
  detail::GridGeometry g;
  explicit Mono(std::size_t n) : w(wl::scatter(wl::monosize(n, 1.0), 0.1, 7)) {
    const double L = w.domain.hi[0];
    g = detail::make_geometry(detail::cell_size_for(1.0, L, L), {0, 0, 0}, {L, L, L},
                              Domain::open());
  }
};

void BM_RadixSort(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  wl::Rng rng(3);
  std::vector<std::uint64_t> keys(n), data, tmp;
  for (auto& k : keys) k = rng.next() & ((1ull << 24) - 1);
  RadixScratch scratch;
  par::ThreadLimit lim(threads_from_env());
  for (auto _ : st) {
    data = keys;
    radix_sort(data, tmp, 24, [](std::uint64_t k) { return k; }, scratch);
    benchmark::DoNotOptimize(data.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * n));
}
BENCHMARK(BM_RadixSort)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_CellBuild(benchmark::State& st) {
  Mono m(static_cast<std::size_t>(st.range(0)));
  detail::CellGrid grid;
  par::ThreadLimit lim(threads_from_env());
  for (auto _ : st) {
    grid.build(m.g, m.w.boxes, nullptr, m.w.boxes.size(), false);
    benchmark::DoNotOptimize(grid.slot.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * m.w.boxes.size()));
}
BENCHMARK(BM_CellBuild)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_ScanSelf(benchmark::State& st) {
  Mono m(static_cast<std::size_t>(st.range(0)));
  detail::CellGrid grid;
  grid.build(m.g, m.w.boxes, nullptr, m.w.boxes.size(), false);
  detail::PairSink sink;
  par::ThreadLimit lim(threads_from_env());
  for (auto _ : st) {
    sink.clear();
    detail::scan_self(m.g, grid, nullptr, sink);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * m.w.boxes.size()));
}
BENCHMARK(BM_ScanSelf)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_ScanCross(benchmark::State& st) {
  // 1e4 cubes of side 10 against N small unit cubes binned on the big cells (Fig. 3 mix).
  const auto ns = static_cast<std::size_t>(st.range(0));
  auto w = wl::scatter(wl::bimodal(10000, 10.0, ns, 1.0), (1e7 + double(ns)) / 1e8, 7);
  std::vector<std::uint32_t> big, small;
  for (std::uint32_t i = 0; i < w.boxes.size(); ++i)
    (longest_side(w.boxes[i]) > 5.0 ? big : small).push_back(i);
  const double L = w.domain.hi[0];
  const auto g = detail::make_geometry(detail::cell_size_for(10.0, L, L), {0, 0, 0}, {L, L, L},
                                       Domain::open());
  detail::CellGrid A, B;
  A.build(g, w.boxes, big.data(), big.size(), false);
  B.build(g, w.boxes, small.data(), small.size(), false);
  detail::PairSink sink;
  par::ThreadLimit lim(threads_from_env());
  for (auto _ : st) {
    sink.clear();
    detail::scan_cross(g, A, B, nullptr, sink);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * w.boxes.size()));
}
BENCHMARK(BM_ScanCross)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_PairMerge(benchmark::State& st) {
  // The pairs of a monosize scan, merged (concatenated and radix-sorted by (i, j)).
  Mono m(static_cast<std::size_t>(st.range(0)));
  detail::CellGrid grid;
  grid.build(m.g, m.w.boxes, nullptr, m.w.boxes.size(), false);
  detail::PairSink sink;
  PairList out;
  par::ThreadLimit lim(threads_from_env());
  for (auto _ : st) {
    st.PauseTiming();
    sink.clear();
    detail::scan_self(m.g, grid, nullptr, sink);
    st.ResumeTiming();
    sink.merge(out, m.w.boxes.size());
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * m.w.boxes.size()));
}
BENCHMARK(BM_PairMerge)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_Detect(benchmark::State& st) {
  const auto method = static_cast<Method>(st.range(0));
  const auto n = static_cast<std::size_t>(st.range(1));
  auto w = wl::scatter(wl::monosize(n, 1.0), 0.1, 7);
  auto det = make_detector(method);
  PairList out;
  par::ThreadLimit lim(threads_from_env());
  for (auto _ : st) {
    if (!det->detect(w.boxes, w.domain, out).ok()) st.SkipWithError("detect failed");
  }
  st.SetLabel(std::string(method_name(method)));
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * n));
}
BENCHMARK(BM_Detect)
    ->ArgsProduct({{static_cast<int>(Method::kMultigrid), static_cast<int>(Method::kSingleGrid)},
                   {100000, 1000000}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
