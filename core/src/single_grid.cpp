#include "mgcd/core/single_grid.hpp"

#include <algorithm>

#include "grid/call_timer.hpp"
#include "grid/cell_grid.hpp"
#include "grid/cell_hash.hpp"
#include "grid/level_scans.hpp"
#include "grid/levels.hpp"
#include "mgcd/core/validate.hpp"

namespace mgcd {

struct SingleGrid::Impl {
  CellStorage storage;
  detail::LevelAssignment levels;
  detail::CellGrid grid;
  detail::CellHash hash;
  detail::PairSink sink;
};

SingleGrid::SingleGrid(CellStorage storage) : impl_(std::make_unique<Impl>()) {
  impl_->storage = storage;
}
SingleGrid::~SingleGrid() = default;

Status SingleGrid::detect(std::span<const Aabb> boxes, const Domain& domain, PairList& out) {
  detail::CallTimer timer;
  out.clear();
  Impl& im = *impl_;
  // The boxes are checked in the level assignment's pass (validate_input's errors).
  if (Status st = im.levels.assign_checked(boxes, domain, {}, detail::Strategy::kRebin,
                                           /*single_level=*/true);
      !st.ok())
    return st;
  reset_stats(boxes.size());
  im.sink.clear();
  if (!boxes.empty()) {
    const detail::LevelInfo& info = im.levels.info(0);
    stats_.seconds.validate = timer.lap();
    Vec3 extent;
    for (int k = 0; k < 3; ++k) extent[k] = info.cmax[k] - info.cmin[k];
    const double cell = detail::cell_size_for(info.s_max, im.levels.max_abs(),
                                              std::max({extent[0], extent[1], extent[2]}));
    const detail::GridGeometry g = detail::make_geometry(cell, info.cmin, info.cmax, domain);
    im.grid.build(g, boxes, nullptr, boxes.size(), im.storage == CellStorage::kHash);
    const detail::CellHash* hash = nullptr;
    if (im.storage == CellStorage::kHash) {
      im.hash.build(im.grid.cell_key);
      hash = &im.hash;
    }
    stats_.seconds.bin = timer.lap();
    detail::scan_self(g, im.grid, hash, im.sink);
    stats_.seconds.scan = timer.lap();
    LevelStats ls;
    ls.cell_size = g.cell_size;
    ls.cell_edge = g.edges();
    ls.native = ls.target = ls.entries = boxes.size();
    ls.native_cells = im.grid.cells();
    stats_.levels.push_back(ls);
  }
  stats_.candidates = im.sink.merge(out, boxes.size()).candidates;
  stats_.pairs = out.size();
  if (!stats_.levels.empty()) stats_.levels[0].pairs = out.size();
  stats_.seconds.merge = timer.lap();
  stats_.seconds.total = timer.total();
  stats_.peak_bytes = im.levels.bytes() + im.grid.bytes() + im.hash.bytes() + im.sink.bytes() +
                      out.capacity() * sizeof(Pair);
  detail::validate_output(boxes, domain, out);
  return Status::Ok();
}

}  // namespace mgcd
