#include "mgcd/core/validate.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "mgcd/core/parallel.hpp"

namespace mgcd {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
constexpr const char* kAxis = "xyz";

// What is wrong with box b, or nullptr if nothing. `axis` receives the offending axis.
const char* box_problem(const Aabb& b, const Domain& d, int& axis) {
  for (int k = 0; k < 3; ++k) {
    axis = k;
    if (!std::isfinite(b.lo[k]) || !std::isfinite(b.hi[k])) return "non-finite coordinate";
    if (b.lo[k] > b.hi[k]) return "lo > hi";
    if (d.periodic[k]) {
      const double L = d.period(k);
      if (!(b.hi[k] - b.lo[k] < 0.5 * L)) return "not shorter than half the period";
      const double w = std::floor((center(b, k) - d.lo[k]) / L);
      if (std::fabs(w) > kMaxWrap) return "centre too many periods outside the domain";
    }
  }
  return nullptr;
}

// The same verdict as box_problem() == nullptr, fast: comparisons only (NaN fails them all).
inline bool box_ok(const Aabb& b, const Domain& d, const double* half_period) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  bool ok = true;
  for (int k = 0; k < 3; ++k) ok &= b.lo[k] > -kInf && b.hi[k] < kInf && b.lo[k] <= b.hi[k];
  if (ok && d.any_periodic()) {
    for (int k = 0; k < 3; ++k) {
      if (!d.periodic[k]) continue;
      if (!(b.hi[k] - b.lo[k] < half_period[k])) return false;
      const double w = std::floor((center(b, k) - d.lo[k]) / d.period(k));
      if (std::fabs(w) > kMaxWrap) return false;
    }
  }
  return ok;
}

}  // namespace

Status validate_input(std::span<const Aabb> boxes, const Domain& d) {
  for (int k = 0; k < 3; ++k) {
    if (!d.periodic[k]) continue;
    if (!std::isfinite(d.lo[k]) || !std::isfinite(d.hi[k]) || !(d.hi[k] > d.lo[k]))
      return Status::Error(StatusCode::kInvalidDomain,
                           fmt::format("periodic axis {} needs finite bounds with lo < hi (got "
                                       "[{}, {}])",
                                       kAxis[k], d.lo[k], d.hi[k]));
  }
  if (boxes.size() >= std::numeric_limits<std::uint32_t>::max())
    return Status::Error(StatusCode::kTooManyBoxes,
                         fmt::format("{} boxes: at most {} are supported (32-bit pair indices)",
                                     boxes.size(), std::numeric_limits<std::uint32_t>::max() - 1));
  const double half[3] = {0.5 * d.period(0), 0.5 * d.period(1), 0.5 * d.period(2)};
  const std::size_t bad = par::reduce(
      std::size_t{0}, boxes.size(), 4096, kNone,
      [&](std::size_t b, std::size_t e, std::size_t acc) {
        if (acc != kNone) return acc;
        for (std::size_t i = b; i < e; ++i)
          if (!box_ok(boxes[i], d, half)) return i;
        return acc;
      },
      [](std::size_t a, std::size_t b) { return a < b ? a : b; });
  if (bad == kNone) return Status::Ok();
  int axis = 0;
  const Aabb& b = boxes[bad];
  const std::string what = box_problem(b, d, axis);
  StatusCode code = StatusCode::kInvalidBox;
  if (what == "not shorter than half the period") code = StatusCode::kBoxTooLarge;
  if (what == "centre too many periods outside the domain") code = StatusCode::kShiftOverflow;
  std::string msg = fmt::format("box {}: {} on axis {} (lo={}, hi={})", bad, what, kAxis[axis],
                                b.lo[axis], b.hi[axis]);
  if (code == StatusCode::kBoxTooLarge)
    msg += fmt::format("; the period is {}, so periodic boxes must be shorter than {}",
                       d.period(axis), 0.5 * d.period(axis));
  if (code == StatusCode::kShiftOverflow)
    msg += fmt::format("; wrap positions into the domain (at most {} periods away)", kMaxWrap);
  return Status::Error(code, std::move(msg), bad);
}

}  // namespace mgcd
