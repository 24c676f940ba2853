#pragma once
/// MGCD: the multigrid contact detector of the paper (Sec. II), O(N) time and memory whatever
/// the size ratio.

#include <memory>

#include "mgcd/core/detector.hpp"

namespace mgcd {

/// How cross-level pairs are found.
enum class MultigridBinning {
  /// The paper: on level m the natives are tested against every smaller object (the target
  /// set), which is binned again on every coarser level: O(N * levels) binning.
  kRebin,
  /// HGrid (Ogarko & Luding 2012): each object is binned once, at its own level; a finer object
  /// queries the coarser levels' cells its box can reach. Every level's grid is alive at once.
  kSingleInsert,
};

/// Levels m = 0 (coarsest) .. M-1 with cell edges C^0 > C^1 > ...; an object is native to the
/// level whose size band holds its longest side; a pair (A, B) with s_A >= s_B is found on
/// A's native level, and only there. Natives of one level are paired through a half stencil.
class Multigrid final : public Detector {
 public:
  explicit Multigrid(const DetectorOptions& options = {},
                     MultigridBinning binning = MultigridBinning::kRebin);
  ~Multigrid() override;
  [[nodiscard]] std::string_view name() const noexcept override;
  [[nodiscard]] Status detect(std::span<const Aabb> boxes, const Domain& domain,
                              PairList& out) override;
  /// Single insert: the filter runs on each worker's pairs before the merge, which then sorts
  /// only the kept ones. Rebin: Detector's default (its per-level counts read the merged pairs).
  [[nodiscard]] Status detect_filtered(std::span<const Aabb> boxes, const Domain& domain,
                                       const PairFilter& filter, PairList& out) override;
  void native_levels(std::vector<std::uint8_t>& out) const override;

 private:
  [[nodiscard]] Status run(std::span<const Aabb> boxes, const Domain& domain,
                           const PairFilter* filter, PairList& out);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mgcd
