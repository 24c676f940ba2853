// The level plan and the statistics the detectors report about it.
#include <gtest/gtest.h>

#include <cmath>

#include "mgcd/core/level_plan.hpp"
#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/workloads.hpp"

namespace mgcd {
namespace {

namespace wl = workloads;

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
