#include "grid/levels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "input_check.hpp"
#include "mgcd/core/assert.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::detail {

namespace {

constexpr std::size_t kGrain = 16384;
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr std::size_t kNoBad = std::numeric_limits<std::size_t>::max();

struct PerLevel {
  std::array<LevelInfo, kMaxLevels> lv;
  int used = 0;
  PerLevel() {
    for (auto& l : lv) {
      l.cmin = {kInf, kInf, kInf};
      l.cmax = {-kInf, -kInf, -kInf};
    }
  }
};

}  // namespace

// What the size pass finds over all boxes.
struct SizeRange {
  double s_min_pos = kInf, s_max = 0.0;
  Vec3 cmin{kInf, kInf, kInf}, cmax{-kInf, -kInf, -kInf};
  std::size_t bad = kNoBad;  // lowest invalid box (checked only when asked)
  WindowHistogram hist;      // the sizes' histogram, when the pass counts it
};

std::string LevelAssignment::assign(std::span<const Aabb> boxes, const Domain& domain,
                                    const LevelPlanOptions& options, Strategy strategy,
                                    bool single_level) {
  return run(boxes, domain, options, strategy, single_level, nullptr);
}

Status LevelAssignment::assign_checked(std::span<const Aabb> boxes, const Domain& domain,
                                       const LevelPlanOptions& options, Strategy strategy,
                                       bool single_level) {
  if (Status st = validate_domain(boxes, domain); !st.ok()) return st;
  std::size_t bad = kNoBad;
  const std::string err = run(boxes, domain, options, strategy, single_level, &bad);
  if (bad != kNoBad) return describe_bad_box(boxes, domain, bad);
  if (!err.empty()) return Status::Error(StatusCode::kInvalidOptions, err);
  return Status::Ok();
}

namespace {

// The size pass: every box's longest side and centre (checked when `checked`), reduced over
// fixed chunks; with `count_hist` the cost model's size histogram from init.hist's window too.
SizeRange size_pass(std::span<const Aabb> boxes, const BoxCheck& check, bool checked,
                    bool count_hist, const SizeRange& init) {
  return par::reduce(
      std::size_t{0}, boxes.size(), kGrain, init,
      [&](std::size_t b, std::size_t e, SizeRange r) {
        for (std::size_t i = b; i < e; ++i) {
          if (checked && !check(boxes[i]) && i < r.bad) r.bad = i;
          const double s = longest_side(boxes[i]);
          if (count_hist) r.hist.add(s);
          if (s > 0.0 && s < r.s_min_pos) r.s_min_pos = s;
          if (s > r.s_max) r.s_max = s;
          for (int k = 0; k < 3; ++k) {
            const double c = center(boxes[i], k);
            r.cmin[k] = std::min(r.cmin[k], c);
            r.cmax[k] = std::max(r.cmax[k], c);
          }
        }
        return r;
      },
      [count_hist](SizeRange a, const SizeRange& b) {
        if (count_hist) a.hist.merge(b.hist);
        a.bad = std::min(a.bad, b.bad);
        a.s_min_pos = std::min(a.s_min_pos, b.s_min_pos);
        a.s_max = std::max(a.s_max, b.s_max);
        for (int k = 0; k < 3; ++k) {
          a.cmin[k] = std::min(a.cmin[k], b.cmin[k]);
          a.cmax[k] = std::max(a.cmax[k], b.cmax[k]);
        }
        return a;
      });
}

// The level pass: each box's level by the plan's thresholds into `level`, and each level's
// count, largest side and centre range.
PerLevel level_pass(std::span<const Aabb> boxes, const LevelPlan& plan, std::uint8_t* level) {
  // Locals for the loop: a store to level (uint8) may alias anything, and the box and threshold
  // pointers would be reloaded after every one.
  const Aabb* bx = boxes.data();
  std::uint8_t* lv = level;
  const double* th = plan.thresholds.data();
  const int nth = static_cast<int>(plan.thresholds.size());
  const int M = plan.levels();
  return par::reduce(
      std::size_t{0}, boxes.size(), kGrain, PerLevel{},
      [bx, lv, th, nth](std::size_t b, std::size_t e, PerLevel acc) {
        for (std::size_t i = b; i < e; ++i) {
          const Aabb& box = bx[i];
          const double s = longest_side(box);
          const int m = LevelPlan::level_of(th, nth, s);
          lv[i] = static_cast<std::uint8_t>(m);
          LevelInfo& l = acc.lv[static_cast<std::size_t>(m)];
          ++l.count;
          l.s_max = std::max(l.s_max, s);
          for (int k = 0; k < 3; ++k) {
            const double c = center(box, k);
            l.cmin[k] = std::min(l.cmin[k], c);
            l.cmax[k] = std::max(l.cmax[k], c);
          }
        }
        return acc;
      },
      [M](PerLevel a, const PerLevel& b) {
        for (int m = 0; m < M; ++m) {
          LevelInfo& x = a.lv[static_cast<std::size_t>(m)];
          const LevelInfo& y = b.lv[static_cast<std::size_t>(m)];
          x.count += y.count;
          x.s_max = std::max(x.s_max, y.s_max);
          for (int k = 0; k < 3; ++k) {
            x.cmin[k] = std::min(x.cmin[k], y.cmin[k]);
            x.cmax[k] = std::max(x.cmax[k], y.cmax[k]);
          }
        }
        return a;
      });
}

}  // namespace

std::string LevelAssignment::run(std::span<const Aabb> boxes, const Domain& domain,
                                 const LevelPlanOptions& options, Strategy strategy,
                                 bool single_level, std::size_t* first_bad) {
  const std::size_t n = boxes.size();
  const bool checked = first_bad != nullptr;
  // The cost model's size histogram is counted in the size pass (one pass over the boxes fewer)
  // unless the previous call came out on one level (monosize input, as a DEM's is on every
  // call): there the histogram is not needed and the counting would only cost. Speed only: the
  // histogram is build_histogram()'s either way.
  const bool want_hist = !single_level && options.cost_model && options.thresholds.empty();
  SizeRange init;
  bool count_hist = want_hist && !last_single_;
  if (count_hist) {
    std::size_t first = 0;
    while (first < n && !(longest_side(boxes[first]) > 0.0)) ++first;
    if (first < n && std::isfinite(longest_side(boxes[first])))
      init.hist.base = window_base_for(longest_side(boxes[first]));
    else
      count_hist = false;
  }
  const SizeRange range = size_pass(boxes, BoxCheck(domain), checked, count_hist, init);
  if (range.bad != kNoBad) {  // the range is meaningless; the caller reports the box
    *first_bad = range.bad;
    return {};
  }
  if (!single_level) {
    if (std::string err = check_level_plan_options(options); !err.empty()) return err;
  }
  // Every coordinate lies within half the largest side of the centre range.
  max_abs_ = 0.0;
  for (int k = 0; k < 3; ++k)
    if (n > 0)
      max_abs_ = std::max({max_abs_, std::fabs(range.cmin[k]) + 0.5 * range.s_max,
                           std::fabs(range.cmax[k]) + 0.5 * range.s_max});
  choose_plan(boxes, domain, options, strategy, single_level, range, count_hist);
  const int M = plan_.levels();
  single_ = M == 1;
  if (want_hist) last_single_ = single_;
  if (single_)
    assign_one_level(range, n);
  else
    assign_levels(boxes);
  return {};
}

void LevelAssignment::choose_plan(std::span<const Aabb> boxes, const Domain& domain,
                                  const LevelPlanOptions& options, Strategy strategy,
                                  bool single_level, const SizeRange& range, bool counted_hist) {
  if (single_level || (options.thresholds.empty() && !(range.s_max > 1.25 * range.s_min_pos))) {
    // One size band (monosize within 25 %, or points only): one level, whatever the plan.
    plan_.thresholds.clear();
  } else if (options.cost_model && options.thresholds.empty()) {
    double volume = 1.0;
    for (int k = 0; k < 3; ++k)
      volume *= domain.periodic[k] ? domain.period(k)
                                   : std::max(range.cmax[k] - range.cmin[k], 0.0) + range.s_max;
    if (!(counted_hist && range.hist.to_histogram(range.s_min_pos, range.s_max, histogram_)))
      build_histogram(boxes, range.s_min_pos, range.s_max, histogram_);
    cost_model_plan(histogram_, volume, strategy, plan_);
  } else {
    make_level_plan(range.s_min_pos, range.s_max, options, plan_);
  }
}

void LevelAssignment::assign_one_level(const SizeRange& range, std::size_t n) {
  // Everything native to the one level: the size pass already has what the level needs.
  LevelInfo one;
  one.count = n;
  one.s_max = range.s_max;
  one.cmin = range.cmin;
  one.cmax = range.cmax;
  info_.assign(1, one);
  order_.clear();  // the identity: ids_from() gives nullptr
  begin_.assign({std::size_t{0}, n});
  suffix_min_.assign(1, range.cmin);
  suffix_max_.assign(1, range.cmax);
}

void LevelAssignment::assign_levels(std::span<const Aabb> boxes) {
  const std::size_t n = boxes.size();
  const int M = plan_.levels();
  level_.resize(n);
  const PerLevel per = level_pass(boxes, plan_, level_.data());
  info_.assign(per.lv.begin(), per.lv.begin() + M);

  // The ids sorted by level (stable: by id within a level), and each level's start.
  order_.resize(n);
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) order_[i] = static_cast<std::uint32_t>(i);
  });
  if (M > 1)
    radix_sort(
        order_, order_tmp_, bits_for(static_cast<std::uint64_t>(M)),
        [this](std::uint32_t i) { return std::uint64_t{level_[i]}; }, radix_);
  begin_.assign(static_cast<std::size_t>(M) + 1, 0);
  for (int m = 0; m < M; ++m)
    begin_[static_cast<std::size_t>(m) + 1] =
        begin_[static_cast<std::size_t>(m)] + info_[static_cast<std::size_t>(m)].count;

  suffix_min_.assign(static_cast<std::size_t>(M), Vec3{kInf, kInf, kInf});
  suffix_max_.assign(static_cast<std::size_t>(M), Vec3{-kInf, -kInf, -kInf});
  Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (int m = M - 1; m >= 0; --m) {
    const LevelInfo& l = info_[static_cast<std::size_t>(m)];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], l.cmin[k]);
      hi[k] = std::max(hi[k], l.cmax[k]);
    }
    suffix_min_[static_cast<std::size_t>(m)] = lo;
    suffix_max_[static_cast<std::size_t>(m)] = hi;
  }
}

void LevelAssignment::pairs_per_level(const PairList& pairs, bool finer_side,
                                      std::vector<std::size_t>& counts) const {
  counts.assign(info_.size(), 0);
  if (single_) {
    counts[0] = pairs.size();
    return;
  }
  for (const Pair& p : pairs) {
    const int a = level_[p.i], b = level_[p.j];
    ++counts[static_cast<std::size_t>(finer_side ? std::max(a, b) : std::min(a, b))];
  }
}

void LevelAssignment::native_levels(std::vector<std::uint8_t>& out) const {
  const std::size_t n = total();
  out.resize(n);
  if (single_) {
    std::fill(out.begin(), out.end(), std::uint8_t{0});
    return;
  }
  // Plan level -> rank among the levels that have natives (empty ones are not reported).
  std::array<std::uint8_t, kMaxLevels> rank{};
  std::uint8_t next = 0;
  for (std::size_t m = 0; m < info_.size(); ++m) {
    rank[m] = next;
    if (info_[m].count > 0) ++next;
  }
  par::parallel_for(0, n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      MGCD_ASSERT(level_[i] < info_.size(), "a box's level is one of the plan's");
      out[i] = rank[level_[i]];
    }
  });
}

std::size_t LevelAssignment::bytes() const noexcept {
  return capacity_bytes(level_) + capacity_bytes(order_) + capacity_bytes(order_tmp_) +
         radix_.bytes();
}

}  // namespace mgcd::detail
