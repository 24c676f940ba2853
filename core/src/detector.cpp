#include "mgcd/core/detector.hpp"

#include <algorithm>
#include <vector>

#include "mgcd/core/brute_force.hpp"
#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/multilevel_boxing.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/single_grid.hpp"

namespace mgcd {

namespace {
struct MethodName {
  Method method;
  std::string_view name;
};
constexpr MethodName kMethods[] = {
    {Method::kMultigrid, "mgcd"},
    {Method::kMultigridSingleInsert, "mgcd-single-insert"},
    {Method::kSingleGrid, "nbs"},
    {Method::kMultilevelBoxing, "boxing"},
    {Method::kBruteForce, "brute"},
};
}  // namespace

Status Detector::detect_filtered(std::span<const Aabb> boxes, const Domain& domain,
                                 const PairFilter& filter, PairList& out) {
  if (Status st = detect(boxes, domain, out); !st.ok()) return st;
  // Fixed blocks compacted in place in parallel, then moved down in block order (each block's
  // kept pairs land at or before where they are, so the serial moves never overwrite a pair not
  // yet moved).
  constexpr std::size_t kBlock = 8192;
  const std::size_t n = out.size(), blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::size_t> kept(blocks, 0);
  par::parallel_for(0, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t s = b * kBlock, e = std::min(n, s + kBlock);
      kept[b] = filter.keep(std::span<Pair>(out.data() + s, e - s));
    }
  });
  std::size_t at = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const auto s = static_cast<std::ptrdiff_t>(b * kBlock);
    if (static_cast<std::size_t>(s) != at)
      std::copy(out.begin() + s, out.begin() + s + static_cast<std::ptrdiff_t>(kept[b]),
                out.begin() + static_cast<std::ptrdiff_t>(at));
    at += kept[b];
  }
  out.resize(at);
  return Status::Ok();
}

std::string_view method_name(Method m) noexcept {
  for (const auto& e : kMethods)
    if (e.method == m) return e.name;
  return "unknown";
}

bool parse_method(std::string_view name, Method& out) noexcept {
  for (const auto& e : kMethods) {
    if (e.name == name) {
      out = e.method;
      return true;
    }
  }
  return false;
}

std::unique_ptr<Detector> make_detector(Method method, const DetectorOptions& options) {
  switch (method) {
    case Method::kMultigrid:
      return std::make_unique<Multigrid>(options, MultigridBinning::kRebin);
    case Method::kMultigridSingleInsert:
      return std::make_unique<Multigrid>(options, MultigridBinning::kSingleInsert);
    case Method::kSingleGrid:
      return std::make_unique<SingleGrid>(options.storage);
    case Method::kMultilevelBoxing:
      return std::make_unique<MultilevelBoxing>(options);
    case Method::kBruteForce:
      return std::make_unique<BruteForce>();
  }
  return nullptr;
}

}  // namespace mgcd
