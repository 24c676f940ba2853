// mgcd-detect's path on small inputs: bytes -> boxes, domain and options -> every detector ->
// pairs, each compared with the brute-force oracle (mgcd::BruteForce). Properties: every method
// returns the same status as the oracle (code and first bad box), and on success exactly the
// oracle's pairs (same (i, j), same periodic shift, same order); the multilevel boxing may
// instead refuse with kResourceLimit.
//
// Input layout (a structured decoding, so that every mutation is a valid detector input):
//   byte 0  bits 0-2 periodic axes x, y, z; bit 3 hash cell storage; bit 4 explicit domain
//           [0, L) (forced when an axis is periodic, as mgcd-detect's --periodic needs
//           --domain); bits 5-7 the level plan (cost model, ratio 2, 1.5, 16, explicit
//           thresholds, a single level)
//   byte 1-3  L_x, L_y, L_z = 1 + (b & 31); byte 1 bit 7: concurrent levels
//   then 4 bytes per box: centre x, y, z on a grid of L/224 steps from -L/14 (so centres fall
//   outside the domain too, and boxes touch exactly), and a size byte: side = L_min * m / 2^q
//   (m = 1 + (s & 7), q = 2 + (s >> 3 & 15)); 255: a NaN coordinate, 254: lo > hi, 253: +inf
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "detect_options.hpp"
#include "fuzz_util.hpp"
#include "mgcd/core/brute_force.hpp"
#include "mgcd/core/detector.hpp"

namespace {

struct Input {
  std::vector<mgcd::Aabb> boxes;
  mgcd::apps::DetectOptions options;
};

Input decode(const std::uint8_t* data, std::size_t size) {
  Input in;
  const std::uint8_t flags = data[0];
  double len[3];
  for (int k = 0; k < 3; ++k) len[k] = 1.0 + static_cast<double>(data[1 + k] & 31);
  const double l_min = std::min({len[0], len[1], len[2]});
  mgcd::apps::DetectOptions& o = in.options;
  for (int k = 0; k < 3; ++k) o.domain.periodic[k] = (flags >> k & 1) != 0;
  o.have_domain = (flags & 0x10) != 0 || o.domain.any_periodic();
  if (o.have_domain)
    for (int k = 0; k < 3; ++k) {
      o.domain.lo[k] = 0.0;
      o.domain.hi[k] = len[k];
    }
  o.detector.storage = (flags & 0x08) != 0 ? mgcd::CellStorage::kHash : mgcd::CellStorage::kSorted;
  o.detector.concurrent_levels = (data[1] & 0x80) != 0;
  // The boxing registers a big box in every fine cell it covers (its documented
  // O(N_b (W_b / W_s)^3)); below its default cap of 2^28 entries that can take gigabytes. A
  // smaller cap keeps every input within the fuzz memory limit and tests the refusal. At 2^18
  // the registering and sorting of those entries took 60 % of the target's time (about 300
  // executions per second on one core); at 2^14 the target runs about 2.2x faster, and the
  // boxing still runs every input whose boxes cover at most 16,384 fine cells in all (one box
  // about 25 fine cells a side).
  o.detector.boxing_max_entries = std::uint64_t{1} << 14;
  mgcd::LevelPlanOptions& plan = o.detector.plan;
  switch (flags >> 5) {
    case 1:
      plan.cost_model = false;
      plan.ratio = 2.0;
      break;
    case 2:
      plan.cost_model = false;
      plan.ratio = 1.5;
      break;
    case 3:
      plan.cost_model = false;
      plan.ratio = 16.0;
      break;
    case 4:
      plan.thresholds = {l_min / 2, l_min / 64, l_min / 1024};
      break;
    case 5:
      plan.thresholds = {1e300};
      break;  // one coarse level above everything
    default:
      break;  // the cost model
  }
  for (std::size_t at = 4; at + 4 <= size; at += 4) {
    mgcd::Aabb b;
    const std::uint8_t s = data[at + 3];
    const double side = l_min * (1.0 + (s & 7)) / std::ldexp(1.0, 2 + (s >> 3 & 15));
    for (int k = 0; k < 3; ++k) {
      const double c = (static_cast<double>(data[at + k]) - 16.0) * len[k] / 224.0;
      b.lo[k] = c - 0.5 * side;
      b.hi[k] = c + 0.5 * side;
    }
    if (s == 255) b.lo[1] = std::numeric_limits<double>::quiet_NaN();
    if (s == 254) std::swap(b.lo[2], b.hi[2]);
    if (s == 253) b.hi[0] = std::numeric_limits<double>::infinity();
    in.boxes.push_back(b);
  }
  return in;
}

std::string describe(const mgcd::Status& s) {
  return "code " + std::to_string(static_cast<int>(s.code)) + " index " + std::to_string(s.index) +
         ": " + s.message;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const Input in = decode(data, size);
  const mgcd::Domain domain = mgcd::apps::resolve_domain(in.options, in.boxes);
  mgcd::BruteForce oracle;
  mgcd::PairList want;
  const mgcd::Status want_status = oracle.detect(in.boxes, domain, want);
  for (const mgcd::Method m : {mgcd::Method::kMultigrid, mgcd::Method::kMultigridSingleInsert,
                               mgcd::Method::kSingleGrid, mgcd::Method::kMultilevelBoxing}) {
    const std::unique_ptr<mgcd::Detector> d = mgcd::make_detector(m, in.options.detector);
    mgcd::PairList got;
    const mgcd::Status st = d->detect(in.boxes, domain, got);
    const std::string who = std::string(d->name()) + ": ";
    if (m == mgcd::Method::kMultilevelBoxing && st.code == mgcd::StatusCode::kResourceLimit)
      continue;
    MGCD_FUZZ_CHECK(st.code == want_status.code && (st.ok() || st.index == want_status.index),
                    who + describe(st) + " but the oracle: " + describe(want_status));
    if (!st.ok()) {
      MGCD_FUZZ_CHECK(!st.message.empty(), who + "an error without a message");
      MGCD_FUZZ_CHECK(got.empty(), who + "pairs left after an error");
      continue;
    }
    MGCD_FUZZ_CHECK(
        got.size() == want.size(),
        who + std::to_string(got.size()) + " pairs, the oracle " + std::to_string(want.size()));
    for (std::size_t k = 0; k < got.size(); ++k)
      MGCD_FUZZ_CHECK(got[k] == want[k],
                      who + "pair " + std::to_string(k) + " (" + std::to_string(got[k].i) + ", " +
                          std::to_string(got[k].j) +
                          ") differs from the "
                          "oracle's (" +
                          std::to_string(want[k].i) + ", " + std::to_string(want[k].j) + ")");
  }
  return 0;
}
