#include "mgcd/core/detector.hpp"

#include "mgcd/core/brute_force.hpp"
#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/multilevel_boxing.hpp"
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
