#pragma once
// Assigns every object its native level and sorts the ids by level, so that a level's natives
// and its finer targets are contiguous: natives(m) = order[begin[m], begin[m+1]) and the finer
// targets of m are the suffix from begin[m+1]. Internal to mgcd::core.

#include <cstdint>
#include <span>
#include <vector>

#include "grid/cost_model.hpp"
#include "grid/huge_alloc.hpp"
#include "mgcd/core/detector.hpp"
#include "mgcd/core/domain.hpp"
#include "mgcd/core/level_plan.hpp"
#include "mgcd/core/radix_sort.hpp"
#include "mgcd/core/status.hpp"

namespace mgcd::detail {

struct SizeRange;

struct LevelInfo {
  std::size_t count = 0;
  double s_max = 0.0;                 // longest side among the natives
  Vec3 cmin{0, 0, 0}, cmax{0, 0, 0};  // centre range of the natives
};

class LevelAssignment {
 public:
  // Plans the levels for `boxes` and assigns them (all to one level when single_level).
  // Returns an error message if the options are bad, else an empty string.
  std::string assign(std::span<const Aabb> boxes, const Domain& domain,
                     const LevelPlanOptions& options, Strategy strategy, bool single_level = false);
  // validate_input() and assign() in one pass over the boxes: the same errors (a bad domain,
  // then the lowest bad box, then bad options), as a Status.
  Status assign_checked(std::span<const Aabb> boxes, const Domain& domain,
                        const LevelPlanOptions& options, Strategy strategy,
                        bool single_level = false);

  [[nodiscard]] int levels() const noexcept { return static_cast<int>(info_.size()); }
  [[nodiscard]] const LevelInfo& info(int m) const { return info_[static_cast<std::size_t>(m)]; }
  // The ids of order[at, ...) (the natives of m from begin(m), the finer from end(m)), or nullptr
  // when every box is on one level: the order is then the identity and is not stored (CellGrid
  // and the registrations read a null id list as 0, 1, 2, ...).
  [[nodiscard]] const std::uint32_t* ids_from(std::size_t at) const noexcept {
    return single_ ? nullptr : order_.data() + at;
  }
  [[nodiscard]] std::size_t begin(int m) const { return begin_[static_cast<std::size_t>(m)]; }
  [[nodiscard]] std::size_t end(int m) const { return begin_[static_cast<std::size_t>(m) + 1]; }
  [[nodiscard]] std::size_t total() const noexcept { return begin_.empty() ? 0 : begin_.back(); }
  // Centre range of every object native to m or finer.
  [[nodiscard]] Vec3 suffix_cmin(int m) const { return suffix_min_[static_cast<std::size_t>(m)]; }
  [[nodiscard]] Vec3 suffix_cmax(int m) const { return suffix_max_[static_cast<std::size_t>(m)]; }
  [[nodiscard]] double max_abs() const noexcept { return max_abs_; }
  [[nodiscard]] int level_of_object(std::uint32_t i) const { return single_ ? 0 : level_[i]; }
  // Every object's level as an index among the levels with natives (coarse to fine: the
  // detectors' DetectStats::levels), for the `total()` objects of the last assignment.
  void native_levels(std::vector<std::uint8_t>& out) const;
  // Pairs per level, a pair counted on the coarser (or, with finer_side, the finer) level of
  // its two objects: where the detectors find it.
  void pairs_per_level(const PairList& pairs, bool finer_side,
                       std::vector<std::size_t>& counts) const;
  [[nodiscard]] const LevelPlan& plan() const noexcept { return plan_; }
  [[nodiscard]] std::size_t bytes() const noexcept;

 private:
  // The steps of an assignment: the size pass (and the checks), the plan, then every box's
  // level and the ids sorted by level (or, on one level, nothing per box).
  std::string run(std::span<const Aabb> boxes, const Domain& domain,
                  const LevelPlanOptions& options, Strategy strategy, bool single_level,
                  std::size_t* first_bad);
  void choose_plan(std::span<const Aabb> boxes, const Domain& domain,
                   const LevelPlanOptions& options, Strategy strategy, bool single_level,
                   const SizeRange& range, bool counted_hist);
  void assign_one_level(const SizeRange& range, std::size_t n);
  void assign_levels(std::span<const Aabb> boxes);

  LevelPlan plan_;
  SizeHistogram histogram_;
  std::vector<LevelInfo> info_;
  HugeVector<std::uint8_t> level_;
  HugeVector<std::uint32_t> order_, order_tmp_;
  std::vector<std::size_t> begin_;
  std::vector<Vec3> suffix_min_, suffix_max_;
  double max_abs_ = 0.0;
  bool single_ = false;  // one level: level_ is not filled
  // The previous call with the cost model came out on one level (see run()).
  bool last_single_ = false;
  RadixScratch radix_;
};

}  // namespace mgcd::detail
