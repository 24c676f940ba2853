#include "mgcd/core/brute_force.hpp"

#include <cmath>

#include "grid/call_timer.hpp"
#include "grid/overlap.hpp"
#include "grid/pair_sink.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/validate.hpp"

namespace mgcd {

struct BruteForce::Impl {
  detail::PairSink sink;
};

BruteForce::BruteForce() : impl_(std::make_unique<Impl>()) {}
BruteForce::~BruteForce() = default;

namespace {
// The shift s on axis k (one of the three images nearest to the centre difference) under which
// b overlaps a, or false when none does.
bool axis_shift(const Aabb& a, const Aabb& b, int k, double period, int& s) {
  const double d = (center(a, k) - center(b, k)) / period;
  const int s0 = static_cast<int>(std::lround(d));
  for (int c : {s0, s0 - 1, s0 + 1}) {
    const double off = static_cast<double>(c) * period;
    if (detail::axis_overlap(a.lo[k], a.hi[k], b.lo[k], b.hi[k], off)) {
      s = c;
      return true;
    }
  }
  return false;
}
}  // namespace

Status BruteForce::detect(std::span<const Aabb> boxes, const Domain& domain, PairList& out) {
  detail::CallTimer timer;
  out.clear();
  if (Status st = validate_input(boxes, domain); !st.ok()) return st;
  reset_stats(boxes.size());
  stats_.seconds.validate = timer.lap();
  impl_->sink.clear();
  const std::size_t n = boxes.size();
  const double period[3] = {domain.periodic[0] ? domain.period(0) : 0.0,
                            domain.periodic[1] ? domain.period(1) : 0.0,
                            domain.periodic[2] ? domain.period(2) : 0.0};
  const bool periodic = domain.any_periodic();
  par::parallel_for(0, n, 64, [&](std::size_t b, std::size_t e) {
    detail::WorkerPairs& w = impl_->sink.local();
    for (std::size_t i = b; i < e; ++i) {
      const Aabb& a = boxes[i];
      for (std::size_t j = i + 1; j < n; ++j) {
        const Aabb& c = boxes[j];
        ++w.candidates;
        if (!periodic) {
          if (detail::overlap_open(a, c)) {
            static constexpr int zero[3] = {0, 0, 0};
            w.emit(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), zero);
          }
          continue;
        }
        int s[3] = {0, 0, 0};
        bool ok = true;
        for (int k = 0; k < 3 && ok; ++k)
          if (period[k] > 0.0) ok = axis_shift(a, c, k, period[k], s[k]);
        // The decision itself is the shared test, so touching boxes agree with the grids.
        if (ok && detail::overlap_shifted(a, c, s, period))
          w.emit(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), s);
      }
    }
  });
  stats_.seconds.scan = timer.lap();
  stats_.candidates = impl_->sink.merge(out, n).candidates;
  stats_.pairs = out.size();
  stats_.seconds.merge = timer.lap();
  stats_.seconds.total = timer.total();
  LevelStats ls;
  ls.native = ls.target = n;
  ls.pairs = out.size();
  stats_.levels.push_back(ls);
  stats_.peak_bytes = impl_->sink.bytes() + out.capacity() * sizeof(Pair);
  detail::validate_output(boxes, domain, out);
  return Status::Ok();
}

}  // namespace mgcd
