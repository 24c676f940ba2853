#include "mgcd/core/multilevel_boxing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "grid/call_timer.hpp"
#include "grid/cell_grid.hpp"
#include "grid/cell_lookup.hpp"
#include "grid/huge_alloc.hpp"
#include "grid/level_scans.hpp"
#include "grid/levels.hpp"
#include "grid/overlap.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/validate.hpp"

namespace mgcd {

namespace {

// One registration of a bigger object in a fine cell. `shift` already folds in the object's
// own wrap: the object translated by (shift + wrap of the fine object) * period overlaps it.
struct Entry {
  std::uint64_t key;
  std::uint32_t id;
  std::array<std::int8_t, 4> shift;
};
static_assert(sizeof(Entry) == 16);

// Per axis, the fine cell coordinates the box (grown by `reach`) covers, in the wrapped frame.
struct Span {
  std::int64_t lo, hi;
  int wrap;
};
inline Span axis_span(const detail::GridGeometry& g, int k, const Aabb& b, double reach) {
  int w = 0;
  (void)g.wrapped(k, center(b, k), w);
  const double off = g.ax[k].periodic ? static_cast<double>(w) * g.ax[k].period : 0.0;
  if (g.ax[k].periodic) {
    // Unwrapped image coordinates, not GridGeometry::coord (it saturates below -2 and above
    // n + 1: a big box reaching several fine cells across the face lost its images there). The
    // box is under half a period and its centre wrapped: |t| < 2 n, in range.
    const detail::AxisCells& a = g.ax[k];
    return Span{detail::floor_int((b.lo[k] - off - reach - a.origin) * a.inv_edge),
                detail::floor_int((b.hi[k] - off + reach - a.origin) * a.inv_edge), w};
  }
  std::int64_t lo = g.coord(k, b.lo[k] - off - reach);
  std::int64_t hi = g.coord(k, b.hi[k] - off + reach);
  lo = std::max<std::int64_t>(lo, 0);
  hi = std::min<std::int64_t>(hi, g.ax[k].n - 1);
  return Span{lo, hi, w};
}

}  // namespace

struct MultilevelBoxing::Impl {
  DetectorOptions options;
  detail::LevelAssignment levels;
  detail::CellGrid fine;
  detail::HugeVector<std::uint64_t> counts;
  detail::HugeVector<Entry> entries, entries_tmp;
  detail::HugeVector<std::uint64_t> entry_key;  // CSR over the registered cells
  detail::HugeVector<std::uint32_t> entry_start;
  RadixScratch radix;
  detail::PairSink sink;
  std::vector<std::size_t> level_pairs;

  std::size_t bytes() const {
    return levels.bytes() + fine.bytes() + detail::capacity_bytes(counts) +
           detail::capacity_bytes(entries) + detail::capacity_bytes(entries_tmp) +
           detail::capacity_bytes(entry_key) + detail::capacity_bytes(entry_start) + radix.bytes() +
           sink.bytes();
  }

  // Registers objects order[0, count) in the fine cells of g. Returns false if too many.
  bool register_coarse(const detail::GridGeometry& g, std::span<const Aabb> boxes,
                       const std::uint32_t* order, std::size_t count, std::uint64_t& total) {
    const double reach = 0.5 * g.cell_size;
    counts.resize(count + 1);
    // A count above the limit is as good as any: saturate there, so that the product of three
    // huge spans cannot wrap around to a small number (found by fuzzing: it wrapped to 0).
    const std::uint64_t saturated = options.boxing_max_entries + 1;
    par::parallel_for(0, count, 4096, [&](std::size_t b, std::size_t e) {
      for (std::size_t t = b; t < e; ++t) {
        std::uint64_t c = 1;
        for (int k = 0; k < 3; ++k) {
          const Span sp = axis_span(g, k, boxes[order[t]], reach);
          const std::uint64_t n = sp.hi >= sp.lo ? static_cast<std::uint64_t>(sp.hi - sp.lo + 1) : 0;
          c = n != 0 && c > saturated / n ? saturated : std::min(c * n, saturated);
        }
        counts[t] = c;
      }
    });
    counts[count] = 0;
    total = par::exclusive_scan(counts);
    if (total > options.boxing_max_entries) return false;
    entries.resize(total);
    par::parallel_for(0, count, 1024, [&](std::size_t b, std::size_t e) {
      for (std::size_t t = b; t < e; ++t) {
        // No cell on some axis: nothing to register (and the other axes' loops, over spans that
        // may be huge, must not run for nothing: fuzzing found that hang).
        if (counts[t + 1] == counts[t]) continue;
        const std::uint32_t id = order[t];
        Span sp[3];
        for (int k = 0; k < 3; ++k) sp[k] = axis_span(g, k, boxes[id], reach);
        std::uint64_t at = counts[t];
        for (std::int64_t x = sp[0].lo; x <= sp[0].hi; ++x) {
          const std::int64_t sx = g.ax[0].periodic ? detail::floor_div(x, g.ax[0].n) : 0;
          for (std::int64_t y = sp[1].lo; y <= sp[1].hi; ++y) {
            const std::int64_t sy = g.ax[1].periodic ? detail::floor_div(y, g.ax[1].n) : 0;
            for (std::int64_t z = sp[2].lo; z <= sp[2].hi; ++z) {
              const std::int64_t sz = g.ax[2].periodic ? detail::floor_div(z, g.ax[2].n) : 0;
              Entry& en = entries[at++];
              en.key = g.key(x - sx * g.ax[0].n, y - sy * g.ax[1].n, z - sz * g.ax[2].n);
              en.id = id;
              // The image at unwrapped cell u lies in cell u - s*n: the object moved by -s
              // periods, from its wrapped frame (-wrap).
              en.shift = {static_cast<std::int8_t>(-sx - sp[0].wrap),
                          static_cast<std::int8_t>(-sy - sp[1].wrap),
                          static_cast<std::int8_t>(-sz - sp[2].wrap), 0};
            }
          }
        }
      }
    });
    radix_sort(
        entries, entries_tmp, g.key_bits, [](const Entry& en) { return en.key; }, radix);
    entry_key.clear();
    entry_start.clear();
    for (std::size_t s = 0; s < entries.size(); ++s) {
      if (s == 0 || entries[s - 1].key != entries[s].key) {
        entry_key.push_back(entries[s].key);
        entry_start.push_back(static_cast<std::uint32_t>(s));
      }
    }
    entry_start.push_back(static_cast<std::uint32_t>(entries.size()));
    return true;
  }

  // Each fine native against the registered bigger objects of its own cell.
  void scan_registered(const detail::GridGeometry& g, std::span<const Aabb> boxes) {
    const double period[3] = {g.ax[0].period, g.ax[1].period, g.ax[2].period};
    const bool periodic = detail::is_periodic(g);
    par::parallel_for(0, fine.cells(), 256, [&](std::size_t c0, std::size_t c1) {
      detail::WorkerPairs& out = sink.local();
      std::size_t pos = static_cast<std::size_t>(
          std::lower_bound(entry_key.begin(), entry_key.end(), fine.cell_key[c0]) -
          entry_key.begin());
      for (std::size_t c = c0; c < c1; ++c) {
        const std::uint64_t key = fine.cell_key[c];
        while (pos < entry_key.size() && entry_key[pos] < key) ++pos;
        if (pos == entry_key.size()) break;
        if (entry_key[pos] != key) continue;
        for (std::uint32_t e = entry_start[pos]; e < entry_start[pos + 1]; ++e) {
          const Entry& en = entries[e];
          const Aabb& big = boxes[en.id];
          for (std::uint32_t s = fine.cell_start[c]; s < fine.cell_start[c + 1]; ++s) {
            ++out.candidates;
            if (periodic) {
              const auto& w = fine.slot[s].wrap;
              const int sh[3] = {en.shift[0] + w[0], en.shift[1] + w[1], en.shift[2] + w[2]};
              if (detail::overlap_shifted(fine.slot[s].box, big, sh, period))
                out.emit(fine.slot[s].id, en.id, sh);
            } else if (detail::overlap_open(fine.slot[s].box, big)) {
              static constexpr int zero[3] = {0, 0, 0};
              out.emit(fine.slot[s].id, en.id, zero);
            }
          }
        }
      }
    });
  }
};

MultilevelBoxing::MultilevelBoxing(const DetectorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
}
MultilevelBoxing::~MultilevelBoxing() = default;

Status MultilevelBoxing::detect(std::span<const Aabb> boxes, const Domain& domain, PairList& out) {
  detail::CallTimer timer;
  out.clear();
  Impl& im = *impl_;
  // The boxes are checked in the level assignment's pass (validate_input's errors).
  if (Status st =
          im.levels.assign_checked(boxes, domain, im.options.plan, detail::Strategy::kBoxing);
      !st.ok())
    return st;
  reset_stats(boxes.size());
  stats_.seconds.validate = timer.lap();
  im.sink.clear();
  const int M = boxes.empty() ? 0 : im.levels.levels();
  std::size_t max_entries = 0;
  for (int m = 0; m < M; ++m) {
    const detail::LevelInfo& info = im.levels.info(m);
    if (info.count == 0) continue;
    detail::CallTimer t;
    const double extent = std::max(
        {info.cmax[0] - info.cmin[0], info.cmax[1] - info.cmin[1], info.cmax[2] - info.cmin[2]});
    const double cell = detail::cell_size_for(info.s_max, im.levels.max_abs(), extent);
    const detail::GridGeometry g = detail::make_geometry(cell, info.cmin, info.cmax, domain);
    im.fine.build(g, boxes, im.levels.ids_from(im.levels.begin(m)), info.count, true);
    std::uint64_t registered = 0;
    if (!im.register_coarse(g, boxes, im.levels.ids_from(0), im.levels.begin(m), registered)) {
      out.clear();
      return Status::Error(
          StatusCode::kResourceLimit,
          fmt::format("multilevel boxing would register {} big-object cell entries on level {} "
                      "(cell {}); the limit is {}: the size ratio is too large for this method",
                      registered, m, g.cell_size, im.options.boxing_max_entries));
    }
    stats_.seconds.bin += t.lap();
    detail::scan_self(g, im.fine, nullptr, im.sink);
    if (registered > 0) im.scan_registered(g, boxes);
    stats_.seconds.scan += t.lap();
    LevelStats ls;
    ls.cell_size = g.cell_size;
    ls.cell_edge = g.edges();
    ls.native = info.count;
    ls.target = info.count + im.levels.begin(m);
    ls.native_cells = im.fine.cells();
    ls.target_cells = im.entry_key.size();
    ls.entries = info.count + registered;
    max_entries = std::max<std::size_t>(max_entries, ls.entries);
    stats_.levels.push_back(ls);
  }
  timer.lap();
  stats_.candidates = im.sink.merge(out, boxes.size()).candidates;
  stats_.pairs = out.size();
  stats_.seconds.merge = timer.lap();
  if (M > 0) {
    std::vector<std::size_t>& per = im.level_pairs;
    im.levels.pairs_per_level(out, /*finer_side=*/true, per);
    std::size_t at = 0;
    for (int m = 0; m < M; ++m)
      if (im.levels.info(m).count > 0) stats_.levels[at++].pairs = per[static_cast<std::size_t>(m)];
  }
  stats_.seconds.total = timer.total();
  stats_.peak_bytes = im.bytes() + out.capacity() * sizeof(Pair);
  detail::validate_output(boxes, domain, out);
  return Status::Ok();
}

void MultilevelBoxing::native_levels(std::vector<std::uint8_t>& out) const {
  impl_->levels.native_levels(out);
}

}  // namespace mgcd
