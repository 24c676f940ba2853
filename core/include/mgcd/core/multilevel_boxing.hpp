#pragma once
/// Iwai et al.'s multilevel boxing, as the paper describes it: the baseline whose cost grows as
/// O(N_b (W_b/W_s)^D).

#include <memory>

#include "mgcd/core/detector.hpp"

namespace mgcd {

/// Levels as in Multigrid, but a pair of a big and a small object is found on the small one's
/// (fine) level: every bigger object is registered in each fine cell its box can reach, so that
/// a small object only looks into its own cell. Time and memory grow with the number of fine
/// cells a big box covers, (W_b/W_s)^D per big object. Registrations beyond
/// DetectorOptions::boxing_max_entries are refused with a clear error rather than exhausting
/// memory.
class MultilevelBoxing final : public Detector {
 public:
  explicit MultilevelBoxing(const DetectorOptions& options = {});
  ~MultilevelBoxing() override;
  [[nodiscard]] std::string_view name() const noexcept override { return "boxing"; }
  [[nodiscard]] Status detect(std::span<const Aabb> boxes, const Domain& domain,
                              PairList& out) override;
  void native_levels(std::vector<std::uint8_t>& out) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mgcd
