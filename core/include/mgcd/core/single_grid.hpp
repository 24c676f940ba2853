#pragma once
/// The paper's NBS baseline: one grid, cell = the largest object.

#include <memory>

#include "mgcd/core/detector.hpp"

namespace mgcd {

/// One grid whose cell edge is the longest box side; only non-empty cells are stored, so memory
/// is O(N) whatever the domain. With diverse sizes every small object is tested against all
/// objects of 27 big cells: O(N (rho_b + rho_s (W_b/W_s)^D)) (paper Eq. 1).
class SingleGrid final : public Detector {
 public:
  explicit SingleGrid(CellStorage storage = CellStorage::kSorted);
  ~SingleGrid() override;
  [[nodiscard]] std::string_view name() const noexcept override { return "nbs"; }
  [[nodiscard]] Status detect(std::span<const Aabb> boxes, const Domain& domain,
                              PairList& out) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mgcd
