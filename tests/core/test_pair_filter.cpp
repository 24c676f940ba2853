// Detector::detect_filtered: every detector's filtered output is the brute-force oracle's pairs
// that the filter keeps, in the same order, at 1 and 4 threads; stats().pairs still counts every
// pair found; a filter that keeps nothing or everything. Multigrid's single insert runs the
// filter before its merge (on blocks of each worker's pairs), every other method after it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "../common/oracle.hpp"
#include "../common/parity_filter.hpp"
#include "mgcd/core/pair_filter.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/workloads.hpp"

namespace mgcd {
namespace {

namespace wl = workloads;

// Keeps a pair by a hash of its ids and shift (about `share` of them): a property of the pair
// alone, as the contract asks, scattered over every run.
class HashFilter final : public testing::KeepIf<HashFilter> {
 public:
  explicit HashFilter(unsigned share_in_8) : share_(share_in_8) {}
  [[nodiscard]] bool kept(const Pair& p) const {
    std::uint64_t h = (std::uint64_t{p.i} * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t{p.j} + 7);
    h ^= static_cast<std::uint64_t>(static_cast<std::uint8_t>(p.shift[0])) << 3;
    h *= 0xBF58476D1CE4E5B9ull;
    return (h >> 61) < share_;
  }

 private:
  unsigned share_;
};

PairList filtered(const PairList& all, const HashFilter& f) {
  PairList out;
  std::copy_if(all.begin(), all.end(), std::back_inserter(out),
               [&](const Pair& p) { return f.kept(p); });
  return out;
}

TEST(DetectFiltered, EveryMethodGivesTheOraclesKeptPairs) {
  // Big among many small, periodic on two axes (image shifts in the pairs), and enough pairs
  // for several of the filtered merge's blocks of 8,192.
  auto w = wl::scatter(wl::power_law(8000, 1.0, 20.0, 3.0, 5), 1.5, 5, {true, true, false});
  const PairList all = testing::oracle(w.boxes, w.domain);
  ASSERT_GT(all.size(), 20000u);
  for (unsigned share : {0u, 3u, 8u}) {
    const HashFilter f(share);
    const PairList want = filtered(all, f);
    // (Every method but Multigrid's single insert takes Detector's default path.)
    for (const auto& v : testing::all_variants()) {
      for (int t : {1, 4}) {
        par::ThreadLimit limit(t);
        auto det = make_detector(v.method, v.options);
        PairList got{Pair{1, 2, {0, 0, 0}, 0}};  // replaced, not appended to
        const Status st = det->detect_filtered(w.boxes, w.domain, f, got);
        if (v.method == Method::kMultilevelBoxing && st.code == StatusCode::kResourceLimit)
          continue;  // (boxing's refusal of this size ratio, as in expect_all_match)
        ASSERT_TRUE(st.ok()) << v.label << ": " << st.message;
        EXPECT_TRUE(got == want) << v.label << ", share " << share << "/8, " << t
                                 << " threads: " << testing::first_difference(got, want);
        EXPECT_EQ(det->stats().pairs, all.size()) << v.label << ": pairs found, not kept";
        // The detector is reused: the same call again, and a plain detect after it.
        ASSERT_TRUE(det->detect_filtered(w.boxes, w.domain, f, got).ok());
        EXPECT_TRUE(got == want) << v.label << " on its second call";
        ASSERT_TRUE(det->detect(w.boxes, w.domain, got).ok());
        EXPECT_TRUE(got == all) << v.label << ": detect after detect_filtered";
      }
    }
  }
}

TEST(DetectFiltered, ABadInputIsStillNamed) {
  std::vector<Aabb> boxes = {Aabb{{0, 0, 0}, {1, 1, 1}}, Aabb{{2, 2, 2}, {1, 1, 1}}};
  Domain d;
  d.lo = {0, 0, 0};
  d.hi = {10, 10, 10};
  const HashFilter f(8);
  for (const auto& v : testing::all_variants()) {
    PairList got;
    const Status st = make_detector(v.method, v.options)->detect_filtered(boxes, d, f, got);
    EXPECT_FALSE(st.ok()) << v.label;
    EXPECT_NE(st.message.find("box 1"), std::string::npos) << v.label << ": " << st.message;
  }
}

}  // namespace
}  // namespace mgcd
