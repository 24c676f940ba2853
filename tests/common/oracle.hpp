#pragma once
// Shared by the core tests: every detector variant, and a comparison against the oracle that
// prints the first difference instead of two pair lists.

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "mgcd/core/brute_force.hpp"
#include "mgcd/core/detector.hpp"

namespace mgcd::testing {

struct Variant {
  std::string label;
  Method method;
  DetectorOptions options;
};

// Boxing registers big objects in every fine cell they cover; tests cap that (2^22 entries)
// and accept the method's refusal where the size ratio makes it infeasible.
inline constexpr std::uint64_t kTestBoxingEntries = std::uint64_t{1} << 22;

inline std::vector<Variant> all_variants() {
  std::vector<Variant> v;
  for (Method m : {Method::kMultigrid, Method::kMultigridSingleInsert, Method::kSingleGrid,
                   Method::kMultilevelBoxing}) {
    DetectorOptions sorted;
    sorted.boxing_max_entries = kTestBoxingEntries;
    v.push_back({std::string(method_name(m)) + "/sorted", m, sorted});
    if (m != Method::kMultilevelBoxing) {
      DetectorOptions hashed;
      hashed.storage = CellStorage::kHash;
      v.push_back({std::string(method_name(m)) + "/hash", m, hashed});
    }
  }
  DetectorOptions conc;
  conc.concurrent_levels = true;
  v.push_back({"mgcd/concurrent-levels", Method::kMultigrid, conc});
  DetectorOptions r4;
  r4.plan.ratio = 4.0;
  v.push_back({"mgcd/ratio4", Method::kMultigrid, r4});
  return v;
}

inline std::string describe(const Pair& p) {
  std::ostringstream os;
  os << "(" << p.i << "," << p.j << " shift " << int(p.shift[0]) << "," << int(p.shift[1]) << ","
     << int(p.shift[2]) << ")";
  return os.str();
}

// Empty string when equal, else the first difference.
inline std::string first_difference(const PairList& got, const PairList& want) {
  std::size_t a = 0, b = 0;
  while (a < got.size() || b < want.size()) {
    if (a < got.size() && b < want.size() && got[a] == want[b]) {
      ++a;
      ++b;
      continue;
    }
    std::ostringstream os;
    os << got.size() << " pairs vs oracle " << want.size() << "; first difference: ";
    if (b >= want.size() || (a < got.size() && pair_key(got[a]) < pair_key(want[b])))
      os << "extra " << describe(got[a]);
    else if (a >= got.size() || pair_key(want[b]) < pair_key(got[a]))
      os << "missing " << describe(want[b]);
    else
      os << "got " << describe(got[a]) << " want " << describe(want[b]);
    return os.str();
  }
  return {};
}

inline PairList oracle(std::span<const Aabb> boxes, const Domain& d) {
  BruteForce bf;
  PairList out;
  const Status st = bf.detect(boxes, d, out);
  EXPECT_TRUE(st.ok()) << st.message;
  return out;
}

// Runs every variant on the input and expects the oracle's pair list, shift for shift.
inline void expect_all_match(std::span<const Aabb> boxes, const Domain& d,
                             const std::string& what) {
  const PairList want = oracle(boxes, d);
  for (const Variant& v : all_variants()) {
    auto det = make_detector(v.method, v.options);
    PairList got;
    const Status st = det->detect(boxes, d, got);
    if (v.method == Method::kMultilevelBoxing && st.code == StatusCode::kResourceLimit) {
      EXPECT_TRUE(got.empty());
      continue;
    }
    ASSERT_TRUE(st.ok()) << what << " / " << v.label << ": " << st.message;
    const std::string diff = first_difference(got, want);
    EXPECT_TRUE(diff.empty()) << what << " / " << v.label << ": " << diff;
    EXPECT_EQ(det->stats().pairs, want.size()) << what << " / " << v.label;
  }
}

}  // namespace mgcd::testing
