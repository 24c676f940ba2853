#include "mgcd/core/validate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "grid/overlap.hpp"
#include "input_check.hpp"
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
    if (std::fabs(b.lo[k]) > kMaxCoordinate || std::fabs(b.hi[k]) > kMaxCoordinate)
      return "coordinate beyond +-2^500 (about 3.3e150)";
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

}  // namespace

namespace detail {

Status validate_domain(std::span<const Aabb> boxes, const Domain& d) {
  for (int k = 0; k < 3; ++k) {
    if (!d.periodic[k]) continue;
    if (!(std::fabs(d.lo[k]) <= kMaxCoordinate && std::fabs(d.hi[k]) <= kMaxCoordinate) ||
        !(d.hi[k] > d.lo[k]))
      return Status::Error(StatusCode::kInvalidDomain,
                           fmt::format("periodic axis {} needs finite bounds within +-2^500 with "
                                       "lo < hi (got [{}, {}])",
                                       kAxis[k], d.lo[k], d.hi[k]));
  }
  if (boxes.size() >= std::numeric_limits<std::uint32_t>::max())
    return Status::Error(StatusCode::kTooManyBoxes,
                         fmt::format("{} boxes: at most {} are supported (32-bit pair indices)",
                                     boxes.size(), std::numeric_limits<std::uint32_t>::max() - 1));
  return Status::Ok();
}

Status describe_bad_box(std::span<const Aabb> boxes, const Domain& d, std::size_t bad) {
  int axis = 0;
  const Aabb& b = boxes[bad];
  const char* problem = box_problem(b, d, axis);
  const std::string what = problem != nullptr ? problem : "invalid box";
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

}  // namespace detail

Status validate_input(std::span<const Aabb> boxes, const Domain& d) {
  if (Status st = detail::validate_domain(boxes, d); !st.ok()) return st;
  const detail::BoxCheck check(d);
  const std::size_t bad = par::reduce(
      std::size_t{0}, boxes.size(), 4096, kNone,
      [&](std::size_t b, std::size_t e, std::size_t acc) {
        if (acc != kNone) return acc;
        for (std::size_t i = b; i < e; ++i)
          if (!check(boxes[i])) return i;
        return acc;
      },
      [](std::size_t a, std::size_t b) { return a < b ? a : b; });
  if (bad == kNone) return Status::Ok();
  return detail::describe_bad_box(boxes, d, bad);
}

std::string check_output(std::span<const Aabb> boxes, const Domain& domain, const PairList& pairs) {
  const std::size_t n = boxes.size();
  double period[3];
  for (int k = 0; k < 3; ++k) period[k] = domain.periodic[k] ? domain.period(k) : 0.0;
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const Pair& p = pairs[q];
    if (!(p.i < p.j && p.j < n))
      return fmt::format("pair {} is ({}, {}) among {} boxes: needs i < j < n", q, p.i, p.j, n);
    if (q > 0 && !(pair_key(pairs[q - 1]) < pair_key(p)))
      return fmt::format("pairs {} ({}, {}) and {} ({}, {}) are not in increasing (i, j) order",
                         q - 1, pairs[q - 1].i, pairs[q - 1].j, q, p.i, p.j);
    const int shift[3] = {p.shift[0], p.shift[1], p.shift[2]};
    for (int k = 0; k < 3; ++k)
      if (!domain.periodic[k] && shift[k] != 0)
        return fmt::format("pair {} ({}, {}) has shift {} on the open axis {}", q, p.i, p.j,
                           shift[k], kAxis[k]);
    if (!detail::overlap_shifted(boxes[p.i], boxes[p.j], shift, period))
      return fmt::format("pair {} ({}, {}) with shift ({}, {}, {}): the boxes do not overlap", q,
                         p.i, p.j, shift[0], shift[1], shift[2]);
  }
  return {};
}

}  // namespace mgcd
