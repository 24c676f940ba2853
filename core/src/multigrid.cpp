#include "mgcd/core/multigrid.hpp"

#include <algorithm>
#include <vector>

#include "grid/call_timer.hpp"
#include "grid/cell_grid.hpp"
#include "grid/cell_hash.hpp"
#include "grid/level_scans.hpp"
#include "grid/levels.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/validate.hpp"

namespace mgcd {

namespace {

// The grids of one level: its natives, and (rebin) the finer targets binned on its cells.
struct LevelWork {
  detail::GridGeometry geometry;
  detail::CellGrid native, finer;
  detail::CellHash native_hash, finer_hash;
  double seconds_bin = 0.0, seconds_scan = 0.0;
  [[nodiscard]] std::size_t bytes() const {
    return native.bytes() + finer.bytes() + native_hash.bytes() + finer_hash.bytes();
  }
};

double max_extent(const Vec3& lo, const Vec3& hi) {
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
}

}  // namespace

struct Multigrid::Impl {
  DetectorOptions options;
  MultigridBinning binning;
  detail::LevelAssignment levels;
  std::vector<LevelWork> work;          // one per level (only work[0] in sequential rebin mode)
  std::vector<LevelStats> level_stats;  // one per level, each written by its own level's task
  std::vector<int> active;              // levels with natives, coarse to fine
  std::vector<std::size_t> level_pairs;
  detail::HugeVector<std::uint32_t> columns;  // scratch of the coarse-side scans
  detail::PairSink sink;

  void record(int m, const LevelWork& w, bool with_finer) {
    LevelStats& ls = level_stats[static_cast<std::size_t>(m)];
    ls.cell_size = w.geometry.cell_size;
    ls.cell_edge = w.geometry.edges();
    ls.native = w.native.size();
    ls.native_cells = w.native.cells();
    ls.target = w.native.size() + (with_finer ? w.finer.size() : 0);
    ls.target_cells = with_finer ? w.finer.cells() : 0;
    ls.entries = ls.target;
  }

  // Paper strategy, level m: bin natives and finer targets on m's cells, scan both.
  void rebin_level(int m, std::span<const Aabb> boxes, const Domain& domain, LevelWork& w) {
    detail::CallTimer t;
    const detail::LevelInfo& info = levels.info(m);
    const Vec3 lo = levels.suffix_cmin(m), hi = levels.suffix_cmax(m);
    const double cell = detail::cell_size_for(info.s_max, levels.max_abs(), max_extent(lo, hi));
    w.geometry = detail::make_geometry(cell, lo, hi, domain);
    const bool hashed = options.storage == CellStorage::kHash;
    w.native.build(w.geometry, boxes, levels.ids_from(levels.begin(m)), info.count, hashed);
    w.finer.build(w.geometry, boxes, levels.ids_from(levels.end(m)), levels.total() - levels.end(m),
                  hashed);
    if (hashed) {
      w.native_hash.build(w.native.cell_key);
      w.finer_hash.build(w.finer.cell_key);
    }
    record(m, w, true);
    w.seconds_bin += t.lap();
    detail::scan_self(w.geometry, w.native, hashed ? &w.native_hash : nullptr, sink);
    detail::scan_cross(w.geometry, w.native, w.finer, hashed ? &w.finer_hash : nullptr, sink);
    w.seconds_scan += t.lap();
  }

  // HGrid strategy, step 1 for level m: bin its natives once on its own cells.
  void bin_level(int m, std::span<const Aabb> boxes, const Domain& domain, LevelWork& w) {
    detail::CallTimer t;
    const detail::LevelInfo& info = levels.info(m);
    const double cell =
        detail::cell_size_for(info.s_max, levels.max_abs(), max_extent(info.cmin, info.cmax));
    w.geometry = detail::make_geometry(cell, info.cmin, info.cmax, domain);
    const bool hashed = options.storage == CellStorage::kHash;
    w.native.build(w.geometry, boxes, levels.ids_from(levels.begin(m)), info.count, hashed);
    if (hashed) w.native_hash.build(w.native.cell_key);
    // A coarse level is queried by every finer object: when its grid is small (at most two
    // cells per object of the input: O(N) memory), a dense table makes each query one load.
    if (!hashed && levels.end(m) < levels.total() &&
        w.geometry.cell_count() <=
            detail::kDenseCellsPerObject * static_cast<double>(levels.total()))
      w.native.build_dense(w.geometry);
    record(m, w, false);
    w.seconds_bin += t.lap();
  }
};

Multigrid::Multigrid(const DetectorOptions& options, MultigridBinning binning)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->binning = binning;
}
Multigrid::~Multigrid() = default;

std::string_view Multigrid::name() const noexcept {
  return impl_->binning == MultigridBinning::kRebin ? "mgcd" : "mgcd-single-insert";
}

Status Multigrid::detect(std::span<const Aabb> boxes, const Domain& domain, PairList& out) {
  return run(boxes, domain, nullptr, out);
}

Status Multigrid::detect_filtered(std::span<const Aabb> boxes, const Domain& domain,
                                  const PairFilter& filter, PairList& out) {
  if (impl_->binning == MultigridBinning::kRebin)
    return Detector::detect_filtered(boxes, domain, filter, out);
  return run(boxes, domain, &filter, out);
}

Status Multigrid::run(std::span<const Aabb> boxes, const Domain& domain, const PairFilter* filter,
                      PairList& out) {
  detail::CallTimer timer;
  out.clear();
  Impl& im = *impl_;
  const auto strategy = im.binning == MultigridBinning::kRebin ? detail::Strategy::kRebin
                                                               : detail::Strategy::kSingleInsert;
  // The boxes are checked in the level assignment's pass (validate_input's errors).
  if (Status st = im.levels.assign_checked(boxes, domain, im.options.plan, strategy); !st.ok())
    return st;
  reset_stats(boxes.size());
  stats_.seconds.validate = timer.lap();
  im.sink.clear();
  const int M = boxes.empty() ? 0 : im.levels.levels();
  std::vector<int>& active = im.active;
  active.clear();
  for (int m = 0; m < M; ++m)
    if (im.levels.info(m).count > 0) active.push_back(m);

  const bool all_alive =
      im.binning == MultigridBinning::kSingleInsert || im.options.concurrent_levels;
  im.work.resize(
      std::max<std::size_t>(im.work.size(), all_alive ? static_cast<std::size_t>(M) : 1));
  for (LevelWork& w : im.work) w.seconds_bin = w.seconds_scan = 0.0;
  im.level_stats.assign(static_cast<std::size_t>(M), LevelStats{});
  auto work_of = [&](int m) -> LevelWork& {
    return im.work[all_alive ? static_cast<std::size_t>(m) : 0];
  };

  if (im.binning == MultigridBinning::kRebin) {
    if (im.options.concurrent_levels) {
      par::TaskGroup group;
      for (int m : active) group.run([&, m] { im.rebin_level(m, boxes, domain, work_of(m)); });
      group.wait();
    } else {
      for (int m : active) im.rebin_level(m, boxes, domain, work_of(m));
    }
  } else {
    par::TaskGroup group;
    for (int m : active) group.run([&, m] { im.bin_level(m, boxes, domain, work_of(m)); });
    group.wait();
    const bool hashed = im.options.storage == CellStorage::kHash;
    // The scans run one after another: the pairs each adds are counted on its coarser level
    // (what pairs_per_level() would count, without a pass over the pairs).
    im.level_pairs.assign(static_cast<std::size_t>(M), 0);
    std::size_t found = im.sink.count();
    auto count_on = [&](int m) {
      const std::size_t now = im.sink.count();
      im.level_pairs[static_cast<std::size_t>(m)] += now - found;
      found = now;
    };
    for (std::size_t f = 0; f < active.size(); ++f) {
      LevelWork& wf = work_of(active[f]);
      detail::CallTimer t;
      detail::scan_self(wf.geometry, wf.native, hashed ? &wf.native_hash : nullptr, im.sink);
      count_on(active[f]);
      for (std::size_t c = 0; c < f; ++c) {
        LevelWork& wc = work_of(active[c]);
        detail::scan_coarse(wc.geometry, wc.native, hashed ? &wc.native_hash : nullptr,
                            wf.geometry, wf.native, im.columns, im.sink);
        count_on(active[c]);
      }
      wf.seconds_scan += t.lap();
    }
  }
  double bin = 0.0, scan = 0.0;
  for (const LevelWork& w : im.work) {
    bin += w.seconds_bin;
    scan += w.seconds_scan;
  }
  stats_.seconds.bin = bin;
  stats_.seconds.scan = scan;
  timer.lap();
  const detail::MergeCounts merged = im.sink.merge(out, boxes.size(), filter);
  stats_.candidates = merged.candidates;
  stats_.pairs = merged.found;
  stats_.seconds.merge = timer.lap();

  if (M > 0 && im.binning == MultigridBinning::kRebin)
    im.levels.pairs_per_level(out, /*finer_side=*/false, im.level_pairs);
  const std::vector<std::size_t>& per_level = im.level_pairs;
  for (int m : active) {
    LevelStats ls = im.level_stats[static_cast<std::size_t>(m)];
    ls.pairs = per_level[static_cast<std::size_t>(m)];
    stats_.levels.push_back(ls);
  }
  stats_.seconds.total = timer.total();
  std::size_t bytes = im.levels.bytes() + im.sink.bytes() + out.capacity() * sizeof(Pair) +
                      detail::capacity_bytes(im.columns);
  for (const LevelWork& w : im.work) bytes += w.bytes();
  stats_.peak_bytes = bytes;
  detail::validate_output(boxes, domain, out);
  return Status::Ok();
}

void Multigrid::native_levels(std::vector<std::uint8_t>& out) const {
  impl_->levels.native_levels(out);
}

}  // namespace mgcd
