// The level plan and the statistics the detectors report about it.
#include <gtest/gtest.h>

#include <cmath>

#include "grid/cost_model.hpp"
#include "mgcd/core/level_plan.hpp"
#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/multilevel_boxing.hpp"
#include "mgcd/core/single_grid.hpp"
#include "mgcd/core/workloads.hpp"

namespace mgcd {
namespace {

namespace wl = workloads;

// The size histogram counted in the size pass (a window from the first box's exponent, shifted
// afterwards) is build_histogram()'s, bin for bin; a size beyond the window reports overflow.
void expect_window_histogram_matches(const std::vector<Aabb>& boxes) {
  double lo = INFINITY, hi = 0.0;
  std::size_t first = 0;
  while (first < boxes.size() && !(longest_side(boxes[first]) > 0.0)) ++first;
  ASSERT_LT(first, boxes.size());
  detail::WindowHistogram w, w2;
  w.base = w2.base = detail::window_base_for(longest_side(boxes[first]));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const double s = longest_side(boxes[i]);
    if (s > 0.0) lo = std::min(lo, s);
    hi = std::max(hi, s);
    (i % 2 == 0 ? w : w2).add(s);  // two partial histograms, merged as the pass's chunks are
  }
  w.merge(w2);
  detail::SizeHistogram expect, got;
  detail::build_histogram(boxes, lo, hi, expect);
  ASSERT_TRUE(w.to_histogram(lo, hi, got));
  EXPECT_EQ(got.first_exponent, expect.first_exponent);
  ASSERT_EQ(got.bins, expect.bins);
  EXPECT_EQ(got.zeros, expect.zeros);
  for (std::size_t b = 0; b < got.count.size(); ++b) {
    EXPECT_EQ(got.count[b], expect.count[b]) << b;
    EXPECT_EQ(got.s_max[b], expect.s_max[b]) << b;
  }
}

TEST(SizeHistogram, CountedInThePassEqualsBuildHistogram) {
  expect_window_histogram_matches(
      wl::scatter(wl::power_law(20000, 1.0, 1000.0, 3.0, 5), 0.1, 5).boxes);
  expect_window_histogram_matches(wl::scatter(wl::bimodal(200, 10.0, 20000, 1.0), 0.1, 6).boxes);
  // Zero-size boxes first (the window starts from the first positive one), and sizes from 2^-20
  // to 2^20 around it.
  std::vector<Aabb> b(300);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double s =
        i < 10 ? 0.0
               : std::ldexp(1.0 + 0.1 * static_cast<double>(i % 7), static_cast<int>(i % 41) - 20);
    b[i] = Aabb{{0, 0, 0}, {s, 0.5 * s, 0.0}};
  }
  expect_window_histogram_matches(b);
}

TEST(SizeHistogram, SizesBeyondTheWindowReportOverflow) {
  detail::WindowHistogram w;
  w.base = detail::window_base_for(1.0);
  w.add(1.0);
  w.add(std::ldexp(1.0, 40));  // 40 octaves above the first: past the window's 32
  detail::SizeHistogram h;
  EXPECT_FALSE(w.to_histogram(1.0, std::ldexp(1.0, 40), h));
}

TEST(LevelPlan, GeometricThresholds) {
  const LevelPlan p = make_level_plan(1.0, 100.0, LevelPlanOptions{});
  ASSERT_GE(p.levels(), 7);
  EXPECT_DOUBLE_EQ(p.thresholds[0], 50.0);
  for (std::size_t k = 1; k < p.thresholds.size(); ++k)
    EXPECT_DOUBLE_EQ(p.thresholds[k], p.thresholds[k - 1] / 2.0);
  EXPECT_EQ(p.level_of(100.0), 0);
  EXPECT_EQ(p.level_of(50.0), 0);
  EXPECT_EQ(p.level_of(49.9), 1);
  EXPECT_EQ(p.level_of(0.0), p.levels() - 1);  // points go to the finest level
}

TEST(LevelPlan, BimodalInputGetsThePapersTwoLevels) {
  // W_b / W_s = 10: exactly two non-empty levels, C_b = W_b and C_s = W_s (paper Sec. III).
  auto w = wl::scatter(wl::bimodal(100, 10.0, 5000, 1.0), 0.1, 3);
  Multigrid mg;
  PairList out;
  ASSERT_TRUE(mg.detect(w.boxes, w.domain, out).ok());
  const auto& lv = mg.stats().levels;
  ASSERT_EQ(lv.size(), 2u);
  EXPECT_NEAR(lv[0].cell_size, 10.0, 1e-6);
  EXPECT_NEAR(lv[1].cell_size, 1.0, 1e-6);
  EXPECT_EQ(lv[0].native, 100u);
  EXPECT_EQ(lv[1].native, 5000u);
  // The paper's target sets: |S_target^b| = N, |S_target^s| = N_s.
  EXPECT_EQ(lv[0].target, 5100u);
  EXPECT_EQ(lv[1].target, 5000u);
  std::size_t pairs = 0;
  for (const auto& l : lv) pairs += l.pairs;
  EXPECT_EQ(pairs, out.size());
}

TEST(LevelPlan, ExplicitThresholdsAreUsed) {
  auto w = wl::scatter(wl::uniform_sizes(3000, 1.0, 8.0, 2), 0.1, 2);
  DetectorOptions opt;
  opt.plan.thresholds = {4.0};
  Multigrid mg(opt);
  PairList out;
  ASSERT_TRUE(mg.detect(w.boxes, w.domain, out).ok());
  ASSERT_EQ(mg.stats().levels.size(), 2u);
  EXPECT_GE(mg.stats().levels[0].cell_size, 4.0);
  EXPECT_LT(mg.stats().levels[1].cell_size, 4.0 * (1 + 1e-6));
}

// Every box's reported level is the one it was binned on: its band of the plan, counted as the
// level's natives, and the level's cell holds it. Empty levels of the plan are not reported,
// so the index skips them.
void expect_native_levels(Detector& d, const wl::Workload& w, std::size_t levels) {
  SCOPED_TRACE(std::string(d.name()));
  PairList out;
  ASSERT_TRUE(d.detect(w.boxes, w.domain, out).ok());
  const auto& lv = d.stats().levels;
  ASSERT_EQ(lv.size(), levels);
  std::vector<std::uint8_t> level;
  d.native_levels(level);
  ASSERT_EQ(level.size(), w.boxes.size());
  std::vector<std::size_t> natives(lv.size(), 0);
  for (std::size_t i = 0; i < level.size(); ++i) {
    ASSERT_LT(level[i], lv.size()) << i;
    ++natives[level[i]];
    const double s = longest_side(w.boxes[i]);
    EXPECT_LE(s, lv[level[i]].cell_size) << i;
    // Not native to a finer level: its side exceeds every finer level's cell.
    if (level[i] + 1u < lv.size()) {
      EXPECT_GT(s, lv[level[i] + 1u].cell_size) << i;
    }
  }
  for (std::size_t m = 0; m < lv.size(); ++m) EXPECT_EQ(natives[m], lv[m].native) << m;
}

TEST(NativeLevels, EachBoxIsReportedOnTheLevelItWasBinnedOn) {
  const auto bimodal = wl::scatter(wl::bimodal(100, 10.0, 5000, 1.0), 0.1, 3);
  const auto spread = wl::scatter(wl::uniform_sizes(4000, 1.0, 30.0, 4), 0.05, 4);
  DetectorOptions gap;  // bands >= 8, [4, 8) and [2, 4) are empty in the bimodal input
  gap.plan.thresholds = {8.0, 4.0, 2.0};
  for (DetectorOptions opt : {DetectorOptions{}, gap}) {
    Multigrid rebin(opt), single(opt, MultigridBinning::kSingleInsert);
    DetectorOptions two = opt;  // (boxing's cost model takes one level for this mix)
    two.plan.cost_model = false;
    MultilevelBoxing boxing(two);
    expect_native_levels(rebin, bimodal, 2);
    expect_native_levels(single, bimodal, 2);
    expect_native_levels(boxing, bimodal, 2);
  }
  DetectorOptions geometric;
  geometric.plan.cost_model = false;  // ratio 2 over sizes 1 .. 30: five levels
  Multigrid rebin(geometric), single(geometric, MultigridBinning::kSingleInsert);
  expect_native_levels(rebin, spread, 5);
  expect_native_levels(single, spread, 5);
  // One level (nbs, or monosize input): every box on level 0.
  SingleGrid nbs;
  expect_native_levels(nbs, bimodal, 1);
  Multigrid mono;
  expect_native_levels(mono, wl::scatter(wl::monosize(3000, 1.0), 0.1, 5), 1);
}

TEST(Memory, IndependentOfTheDomainExtent) {
  // 3e5 unit boxes spread over a domain of 1e5 per axis: 1e15 unit cells. Bytes per object must
  // be those of a dense input, not of the domain.
  const std::size_t n = 300000;
  wl::Rng rng(8);
  std::vector<Aabb> sparse(n);
  for (auto& b : sparse) {
    const Vec3 p{rng.uniform(0, 1e5), rng.uniform(0, 1e5), rng.uniform(0, 1e5)};
    b = Aabb{p, {p[0] + 1, p[1] + 1, p[2] + 1}};
  }
  auto dense = wl::scatter(wl::monosize(n, 1.0), 0.1, 8);
  Multigrid a, b;
  PairList out;
  ASSERT_TRUE(a.detect(sparse, Domain::open(), out).ok());
  ASSERT_TRUE(b.detect(dense.boxes, dense.domain, out).ok());
  const double per_sparse = double(a.stats().peak_bytes) / n;
  const double per_dense = double(b.stats().peak_bytes) / n;
  EXPECT_LT(per_sparse, 400.0);
  EXPECT_LT(per_sparse, 1.2 * per_dense);
}

}  // namespace
}  // namespace mgcd
