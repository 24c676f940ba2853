#pragma once
/// The O(N^2) oracle every detector is tested against (tests and small inputs only).

#include <memory>

#include "mgcd/core/detector.hpp"

namespace mgcd {

/// Tests every pair once. On periodic axes each pair is tested at its minimum image.
class BruteForce final : public Detector {
 public:
  BruteForce();
  ~BruteForce() override;
  [[nodiscard]] std::string_view name() const noexcept override { return "brute"; }
  [[nodiscard]] Status detect(std::span<const Aabb> boxes, const Domain& domain,
                              PairList& out) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mgcd
