// Every detector against the brute-force oracle, pair for pair and shift for shift, on seeded
// randomized and degenerate inputs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "../common/oracle.hpp"
#include "mgcd/core/multigrid.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/workloads.hpp"

namespace mgcd {
namespace {

using testing::expect_all_match;
namespace wl = workloads;

constexpr std::uint64_t kSeeds[] = {1, 2, 3};

TEST(DetectorsMatchBruteForce, Monosize) {
  for (auto seed : kSeeds)
    for (double rho : {0.05, 0.3, 1.0}) {
      auto w = wl::scatter(wl::monosize(1500, 1.0), rho, seed);
      expect_all_match(w.boxes, w.domain, "monosize rho=" + std::to_string(rho));
    }
}

TEST(DetectorsMatchBruteForce, Bimodal) {
  for (auto seed : kSeeds)
    for (double ratio : {2.0, 10.0, 100.0}) {
      auto w = wl::scatter(wl::bimodal(40, ratio, 1500, 1.0), 0.2, seed);
      expect_all_match(w.boxes, w.domain, "bimodal ratio=" + std::to_string(ratio));
    }
}

TEST(DetectorsMatchBruteForce, UniformSizesUpTo1000) {
  for (auto seed : kSeeds) {
    auto w = wl::scatter(wl::uniform_sizes(1200, 1.0, 1000.0, seed), 0.3, seed);
    expect_all_match(w.boxes, w.domain, "uniform [1,1000]");
  }
}

TEST(DetectorsMatchBruteForce, TruncatedPowerLaw) {
  for (auto seed : kSeeds)
    for (double smax : {10.0, 100.0, 1000.0}) {
      auto w = wl::scatter(wl::power_law(2000, 1.0, smax, 3.0, seed), 0.2, seed);
      expect_all_match(w.boxes, w.domain, "power law smax=" + std::to_string(smax));
    }
}

TEST(DetectorsMatchBruteForce, Clustered) {
  for (auto seed : kSeeds) {
    auto w = wl::clustered(wl::power_law(1500, 1.0, 20.0, 2.5, seed), 0.01, 5, 0.02, seed);
    expect_all_match(w.boxes, w.domain, "clustered");
  }
}

TEST(DetectorsMatchBruteForce, AllBoxesIdentical) {
  std::vector<Aabb> boxes(200, Aabb{{1, 2, 3}, {2, 3.5, 4}});
  expect_all_match(boxes, Domain::open(), "identical");
}

TEST(DetectorsMatchBruteForce, ZeroExtentBoxes) {
  // Points on a coarse lattice, many coincident: pairs are exactly the coincident ones.
  wl::Rng rng(7);
  std::vector<Aabb> boxes;
  for (int i = 0; i < 800; ++i) {
    const Vec3 p{std::floor(rng.uniform(0, 8)), std::floor(rng.uniform(0, 8)),
                 std::floor(rng.uniform(0, 8))};
    boxes.push_back(Aabb{p, p});
  }
  expect_all_match(boxes, Domain::open(), "points");
  // Points mixed with real boxes (a zero size must not break the level plan).
  for (int i = 0; i < 300; ++i) {
    const double x = rng.uniform(0, 8), y = rng.uniform(0, 8), z = rng.uniform(0, 8);
    const double s = rng.uniform(0.1, 2.0);
    boxes.push_back(Aabb{{x, y, z}, {x + s, y + s, z + 0.5 * s}});
  }
  // Flat boxes: zero extent on one axis only.
  for (int i = 0; i < 100; ++i) {
    const double x = rng.uniform(0, 8), y = rng.uniform(0, 8), z = std::floor(rng.uniform(0, 8));
    boxes.push_back(Aabb{{x, y, z}, {x + 1.0, y + 0.7, z}});
  }
  expect_all_match(boxes, Domain::open(), "points + boxes + flat");
}

TEST(DetectorsMatchBruteForce, ExactFaceEdgeAndCornerContact) {
  // Unit cubes on the integer lattice: each touches its 26 neighbours (closed intervals).
  std::vector<Aabb> boxes;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 8; ++z)
        boxes.push_back(Aabb{{double(x), double(y), double(z)}, {x + 1.0, y + 1.0, z + 1.0}});
  const PairList want = testing::oracle(boxes, Domain::open());
  // 3D lattice 8^3: touching pairs = sum over the 13 forward directions.
  std::size_t expect = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        expect += std::size_t(8 - std::abs(dx)) * (8 - std::abs(dy)) * (8 - std::abs(dz));
      }
  EXPECT_EQ(want.size(), expect / 2);
  expect_all_match(boxes, Domain::open(), "lattice contact");
  // The same lattice periodic in x, y, z with period 8: every cube touches 26 neighbours.
  Domain d{{0, 0, 0}, {8, 8, 8}, {true, true, true}};
  EXPECT_EQ(testing::oracle(boxes, d).size(), 512u * 26 / 2);
  expect_all_match(boxes, d, "periodic lattice contact");
}

TEST(DetectorsMatchBruteForce, ObjectSpanningManyCells) {
  auto w = wl::scatter(wl::monosize(2000, 1.0), 0.2, 11);
  const double L = w.domain.hi[0];
  w.boxes.push_back(Aabb{{0.1 * L, 0.2 * L, 0.3 * L}, {0.8 * L, 0.6 * L, 0.5 * L}});
  w.boxes.push_back(Aabb{{0.0, 0.45 * L, 0.0}, {L, 0.46 * L, L}});  // a thin slab
  expect_all_match(w.boxes, w.domain, "spanning");
}

TEST(DetectorsMatchBruteForce, PeriodicAxesWithStraddlingBoxes) {
  const std::array<std::array<bool, 3>, 4> axes = {
      {{true, false, false}, {true, true, false}, {true, true, true}, {false, false, true}}};
  for (auto seed : kSeeds)
    for (const auto& per : axes) {
      auto w = wl::scatter(wl::power_law(1500, 1.0, 8.0, 2.5, seed), 0.3, seed, per);
      std::string what = "periodic ";
      for (int k = 0; k < 3; ++k) what += per[k] ? "xyz"[k] : '-';
      expect_all_match(w.boxes, w.domain, what);
    }
}

TEST(DetectorsMatchBruteForce, PeriodicCentresOutsideTheDomain) {
  // Centres up to a few periods away: they are wrapped; shifts are in raw coordinates.
  wl::Rng rng(5);
  auto w = wl::scatter(wl::monosize(1000, 1.0), 0.3, 5, {true, true, false});
  const double L = w.domain.hi[0];
  for (auto& b : w.boxes) {
    const double dx = L * std::floor(rng.uniform(-3, 4)), dy = L * std::floor(rng.uniform(-2, 2));
    b.lo[0] += dx;
    b.hi[0] += dx;
    b.lo[1] += dy;
    b.hi[1] += dy;
  }
  expect_all_match(w.boxes, w.domain, "periodic, centres outside");
}

TEST(DetectorsMatchBruteForce, PeriodicWithOneOrTwoCellsPerAxis) {
  // Boxes almost half the period: the grid has 2 cells per axis (or 1), so several images of
  // a cell are neighbours at once.
  for (auto seed : kSeeds)
    for (double s : {0.45, 0.3}) {
      wl::Rng rng(seed);
      std::vector<Aabb> boxes;
      for (int i = 0; i < 60; ++i) {
        const double x = rng.uniform(0, 1), y = rng.uniform(0, 1), z = rng.uniform(0, 1);
        const double e = s * rng.uniform(0.5, 1.0);
        boxes.push_back(Aabb{{x, y, z}, {x + e, y + e * 0.9, z + e * 0.8}});
      }
      expect_all_match(boxes, Domain{{0, 0, 0}, {1, 1, 1}, {true, true, true}},
                       "few cells s=" + std::to_string(s));
    }
}

TEST(DetectorsMatchBruteForce, SparseHugeDomain) {
  // 1500 boxes of size 1 in a domain of 1e7 per axis (1e21 unit cells): clusters of
  // overlapping pairs far apart. Memory must stay O(N) (the grid coarsens its key space).
  wl::Rng rng(3);
  std::vector<Aabb> boxes;
  for (int c = 0; c < 300; ++c) {
    const Vec3 p{rng.uniform(0, 1e7), rng.uniform(0, 1e7), rng.uniform(0, 1e7)};
    for (int k = 0; k < 5; ++k) {
      const Vec3 q{p[0] + rng.uniform(0, 1.5), p[1] + rng.uniform(0, 1.5),
                   p[2] + rng.uniform(0, 1.5)};
      boxes.push_back(Aabb{q, {q[0] + 1, q[1] + 1, q[2] + 1}});
    }
  }
  expect_all_match(boxes, Domain::open(), "sparse huge");
  Multigrid mg;
  PairList out;
  ASSERT_TRUE(mg.detect(boxes, Domain::open(), out).ok());
  EXPECT_LT(mg.stats().peak_bytes, 4u << 20) << "buffers must be O(N), not O(domain)";
}

TEST(DetectorsMatchBruteForce, EmptyAndSingle) {
  std::vector<Aabb> none;
  expect_all_match(none, Domain::open(), "empty");
  std::vector<Aabb> one{Aabb{{0, 0, 0}, {1, 1, 1}}};
  expect_all_match(one, Domain::open(), "single");
}

// Few coarse objects among many finer ones (a binary mixture, size ratio 10 and 1000): single
// insert may then scan the coarse level from its natives' side (covers of the finer cells).
TEST(DetectorsMatchBruteForce, FewBigAmongManySmall) {
  const std::array<std::array<bool, 3>, 4> axes = {
      {{false, false, false}, {true, true, false}, {true, true, true}, {false, true, false}}};
  for (auto seed : kSeeds)
    for (double ratio : {10.0, 1000.0})
      for (const auto& per : axes) {
        auto w =
            wl::scatter(wl::bimodal(6, ratio, 3000, 1.0), ratio > 100.0 ? 0.02 : 0.4, seed, per);
        std::string what = "few big ratio=" + std::to_string(ratio) + " ";
        for (int k = 0; k < 3; ++k) what += per[k] ? "xyz"[k] : '-';
        expect_all_match(w.boxes, w.domain, what);
      }
}

// Two explicit levels on a unit periodic domain whose grids have 2 or 3 cells per periodic
// axis (every cell a face cell, images of one cell side by side), centres inside and several
// periods outside the domain, an open axis of one cell; the finer level dense enough for the
// coarse-side scan. Every multigrid variant against the oracle, and the per-level pair counts
// summing to the pairs.
TEST(DetectorsMatchBruteForce, TwoLevelsOnFewPeriodicCells) {
  struct Case {
    double big, small, threshold;
    int n_big, n_small;
  };
  // Coarse cells per axis: floor(1 / big); finer: floor(1 / small).
  const Case cases[] = {{0.45, 0.05, 0.2, 4, 1500},  // 2 coarse cells, 20 finer
                        {0.3, 0.05, 0.2, 5, 1500},   // 3 coarse cells
                        {0.45, 0.3, 0.4, 4, 60},     // 2 coarse, 3 finer cells
                        {0.48, 0.36, 0.42, 3, 40}};  // 2 and 2
  const std::array<std::array<bool, 3>, 3> axes = {
      {{true, true, false}, {true, true, true}, {true, false, true}}};
  for (auto seed : kSeeds)
    for (const Case& c : cases)
      for (const auto& per : axes)
        for (bool outside : {false, true}) {
          wl::Rng rng(seed);
          std::vector<Aabb> boxes;
          for (int i = 0; i < c.n_big + c.n_small; ++i) {
            const double e = (i < c.n_big ? c.big : c.small) * rng.uniform(0.9, 1.0);
            Vec3 lo;
            for (int k = 0; k < 3; ++k) {
              lo[k] = per[k] ? rng.uniform(0, 1) : rng.uniform(0, 0.01);  // open: one cell
              if (outside && per[k]) lo[k] += std::floor(rng.uniform(-3, 4));
            }
            boxes.push_back(Aabb{lo, {lo[0] + e, lo[1] + e, lo[2] + e}});
          }
          const Domain d{{0, 0, 0}, {1, 1, 1}, per};
          const PairList want = testing::oracle(boxes, d);
          std::string what = "big " + std::to_string(c.big) + " small " + std::to_string(c.small);
          for (int k = 0; k < 3; ++k) what += per[k] ? "xyz"[k] : '-';
          if (outside) what += " outside";
          for (Method m : {Method::kMultigridSingleInsert, Method::kMultigrid})
            for (CellStorage st : {CellStorage::kSorted, CellStorage::kHash}) {
              DetectorOptions o;
              o.storage = st;
              o.plan.thresholds = {c.threshold};
              auto det = make_detector(m, o);
              PairList got;
              ASSERT_TRUE(det->detect(boxes, d, got).ok()) << what;
              const std::string diff = testing::first_difference(got, want);
              EXPECT_TRUE(diff.empty()) << what << " / " << method_name(m) << ": " << diff;
              std::size_t sum = 0;
              for (const LevelStats& ls : det->stats().levels) sum += ls.pairs;
              EXPECT_EQ(sum, want.size()) << what << " / " << method_name(m);
            }
        }
}

// Boxes that touch exactly across a periodic seam, up to a rounding of the translated face (the
// fuzz target detect's find, tests/fuzz/corpus/detect): a box A at x [3.84, 4.09] of a period
// of 4 and 24 identical boxes B at [-0.41, -0.16]. The oracle met the pairs as (A, B) and
// tested A.lo <= B.hi + 4; the multigrid met them as (B, A) and tested A.lo - 4 <= B.hi, which
// rounded the other way: 24 pairs lost. The one box test (core/src/grid/overlap.hpp) is now the
// same whichever way a pair is met.
TEST(DetectorsMatchBruteForce, TouchingAcrossAPeriodicSeamInEitherOrder) {
  const double len[3] = {4.0, 1.0, 23.0};
  // The fuzz target's decoding: centre byte c -> (c - 16) L / 224; size byte s -> a cube of
  // side (1 + (s & 7)) / 2^(2 + (s >> 3 & 15)) (the shortest period is 1).
  const auto box = [&](int cx, int cy, int cz, int s) {
    const double side = (1.0 + (s & 7)) / std::ldexp(1.0, 2 + (s >> 3 & 15));
    Aabb b;
    const int c[3] = {cx, cy, cz};
    for (int k = 0; k < 3; ++k) {
      const double m = (static_cast<double>(c[k]) - 16.0) * len[k] / 224.0;
      b.lo[k] = m - 0.5 * side;
      b.hi[k] = m + 0.5 * side;
    }
    return b;
  };
  std::vector<Aabb> boxes{box(0xee, 0xff, 0x00, 0x00)};
  for (int i = 0; i < 24; ++i) boxes.push_back(box(0, 0, 0, 0));
  boxes.push_back(box(0x00, 0x00, 0x7d, 0xd8));
  boxes.push_back(box(0x71, 0xc7, 0x62, 0xf2));
  const Domain d{{0, 0, 0}, {len[0], len[1], len[2]}, {true, true, true}};
  const PairList want = testing::oracle(boxes, d);
  EXPECT_EQ(want.size(), 24u * 23u / 2u + 24u);  // the Bs among themselves, and each with A
  DetectorOptions o;
  o.plan.cost_model = false;
  o.plan.ratio = 1.5;
  o.concurrent_levels = true;
  for (const bool concurrent : {false, true}) {
    o.concurrent_levels = concurrent;
    for (Method m : {Method::kMultigrid, Method::kMultigridSingleInsert, Method::kSingleGrid}) {
      PairList got;
      ASSERT_TRUE(make_detector(m, o)->detect(boxes, d, got).ok());
      EXPECT_TRUE(testing::first_difference(got, want).empty())
          << method_name(m) << ": " << got.size() << " pairs, the oracle " << want.size();
    }
  }
  expect_all_match(boxes, d, "touching across the seam");
}

TEST(DetectorsDeterminism, SameOutputFor1248Threads) {
  auto w = wl::scatter(wl::power_law(20000, 1.0, 50.0, 3.0, 9), 0.3, 9, {true, false, true});
  for (const auto& v : testing::all_variants()) {
    PairList ref;
    {
      par::ThreadLimit one(1);
      ASSERT_TRUE(make_detector(v.method, v.options)->detect(w.boxes, w.domain, ref).ok());
    }
    for (int t : {2, 4, 8}) {
      par::ThreadLimit limit(t);
      PairList got;
      ASSERT_TRUE(make_detector(v.method, v.options)->detect(w.boxes, w.domain, got).ok());
      EXPECT_TRUE(got == ref) << v.label << " differs at " << t << " threads";
    }
  }
}

}  // namespace
}  // namespace mgcd
