// The cut's halo (dem/src/halo.hpp): every end of a cross pair exported once, by its owner, in
// slot order; each cross pair pointing at the records of its two ends; the incoming side's
// history and flag copied from the list's; and a piece's records holding its particles' data.
// (That a step over the halo gives the gather's state bitwise is test_force_pieces.cpp's.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <vector>

#include "halo.hpp"
#include "pieces.hpp"
#include "mgcd/core/workloads.hpp"

namespace mgcd::dem {
namespace {

using detail::CutHalo;
using detail::PieceLayout;

struct Cut {
  PairList pairs;
  std::vector<std::uint32_t> i_start;
  PieceLayout layout;
};

// n particles, random pairs (i < j, sorted, unique; a few long ones so that pieces far apart
// share pairs), cut into `pieces` pieces of equal cost.
Cut make_cut(std::uint32_t n, std::size_t pieces, std::uint64_t seed) {
  workloads::Rng rng(seed);
  std::set<std::pair<std::uint32_t, std::uint32_t>> set;
  for (std::uint32_t i = 0; i + 1 < n; ++i) {
    const int k = static_cast<int>(rng.uniform(0.0, 4.0));
    for (int e = 0; e < k; ++e) {
      const double span = rng.uniform(0.0, 1.0) < 0.05 ? n : 40.0;
      const auto j = static_cast<std::uint32_t>(i + 1 + rng.uniform(0.0, span));
      if (j < n) set.emplace(i, j);
    }
  }
  Cut c;
  for (const auto& [i, j] : set)  // (image shifts of -1, 0, 1: the halo carries them)
    c.pairs.push_back(Pair{i, j,
                           {static_cast<std::int8_t>(static_cast<int>((i + j) % 3) - 1),
                            static_cast<std::int8_t>(static_cast<int>((i * j) % 3) - 1), 0},
                           0});
  c.i_start.assign(n + 1, 0);
  for (const Pair& p : c.pairs) ++c.i_start[p.i + 1];
  for (std::uint32_t i = 0; i < n; ++i) c.i_start[i + 1] += c.i_start[i];
  detail::make_leaves(n, c.layout);
  const std::vector<double> cost(c.layout.leaf.size() - 1, 1.0);
  detail::build_pieces(pieces, c.pairs, c.i_start, cost, c.layout);
  return c;
}

std::size_t piece_of(const PieceLayout& l, std::uint32_t s) {
  return static_cast<std::size_t>(std::upper_bound(l.first.begin(), l.first.end(), s) -
                                  l.first.begin()) -
         1;
}

TEST(CutHalo, ExportsTheIOfEveryCrossPairOnceInItsOwnersRun) {
  for (std::size_t pieces : {2u, 3u, 7u}) {
    const Cut c = make_cut(2000, pieces, 11 + pieces);
    const PieceLayout& l = c.layout;
    ASSERT_EQ(l.pieces(), pieces);
    ASSERT_GT(l.cross_pairs(), 0u);
    std::vector<Vec3d> history(c.pairs.size());
    std::vector<std::uint8_t> touched(c.pairs.size());
    for (std::size_t q = 0; q < c.pairs.size(); ++q) {
      history[q] = Vec3d(static_cast<double>(q), -1.0, 0.5);
      touched[q] = static_cast<std::uint8_t>(q % 3 == 0);
    }
    CutHalo h;
    h.current = true;
    h.build(l, c.pairs, history, touched, {});
    EXPECT_FALSE(h.current) << "a new cut's halo is not current";

    // The exports are exactly the i of the pairs whose ends lie in two pieces (the far end of
    // the incoming side, which computes the pair); and each piece's receivers are exactly the
    // pieces of the j of its cross pairs.
    std::set<std::uint32_t> ends;
    std::vector<std::set<std::uint32_t>> receivers(pieces);
    for (const Pair& p : c.pairs)
      if (piece_of(l, p.i) != piece_of(l, p.j)) {
        ends.insert(p.i);
        receivers[piece_of(l, p.i)].insert(static_cast<std::uint32_t>(piece_of(l, p.j)));
      }
    ASSERT_EQ(h.to_first.size(), pieces + 1);
    for (std::size_t m = 0; m < pieces; ++m)
      EXPECT_EQ(std::vector<std::uint32_t>(h.to.begin() + h.to_first[m],
                                           h.to.begin() + h.to_first[m + 1]),
                std::vector<std::uint32_t>(receivers[m].begin(), receivers[m].end()));
    EXPECT_EQ(std::set<std::uint32_t>(h.slot.begin(), h.slot.end()), ends);
    ASSERT_EQ(h.slot.size(), ends.size()) << "an end exported twice";
    ASSERT_EQ(h.first.size(), pieces + 1);
    EXPECT_EQ(h.first.front(), 0u);
    EXPECT_EQ(h.first.back(), h.slot.size());
    for (std::size_t m = 0; m < pieces; ++m)
      for (std::uint32_t e = h.first[m]; e < h.first[m + 1]; ++e) {
        EXPECT_EQ(piece_of(l, h.slot[e]), m) << "record " << e << " in another piece's run";
        if (e > h.first[m]) {
          EXPECT_LT(h.slot[e - 1], h.slot[e]);
        }
      }
    // Every cross pair points at its i's record and at its incoming place.
    ASSERT_EQ(h.ghost_i.size(), l.cross_pairs());
    ASSERT_EQ(h.place_of.size(), l.cross_pairs());
    for (std::size_t k = 0; k < l.cross_pairs(); ++k) {
      const Pair& p = c.pairs[l.cross[k]];
      EXPECT_EQ(h.slot[h.ghost_i[k]], p.i);
      EXPECT_EQ(l.incoming[h.place_of[k]], k);
    }
    // The incoming side starts from the list's history and flag.
    ASSERT_EQ(h.incoming_history.size(), l.incoming.size());
    for (std::size_t k = 0; k < l.incoming.size(); ++k) {
      const std::uint32_t q = l.cross[l.incoming[k]];
      EXPECT_EQ(h.incoming_history[k], history[q]);
      EXPECT_EQ(h.incoming_touched[k], touched[q]);
    }
    // The incoming list joins its particles 2k and 2k + 1 (counted from the piece's first
    // place) with the pair's image shift.
    ASSERT_EQ(h.in_side.pairs.size(), l.incoming.size());
    for (std::size_t m = 0; m < pieces; ++m)
      for (std::uint32_t k = l.in_first[m]; k < l.in_first[m + 1]; ++k) {
        const Pair& p = c.pairs[l.cross[l.incoming[k]]];
        EXPECT_EQ(h.in_side.pairs[k].i, 2 * (k - l.in_first[m]));
        EXPECT_EQ(h.in_side.pairs[k].j, 2 * (k - l.in_first[m]) + 1);
        EXPECT_EQ(h.in_side.pairs[k].shift, p.shift);
      }
    EXPECT_TRUE(h.in_side.eta.empty()) << "no dashpot coefficients given, none copied";
  }
}

TEST(CutHalo, APiecesRecordsHoldItsParticlesData) {
  const Cut c = make_cut(1500, 3, 5);
  CutHalo h;
  h.build(c.layout, c.pairs, std::vector<Vec3d>(c.pairs.size(), Vec3d::Zero()),
          std::vector<std::uint8_t>(c.pairs.size(), 0), {});
  ParticleStore p;
  p.resize(1500);
  for (std::size_t s = 0; s < p.size(); ++s) {
    const double a = static_cast<double>(s);
    p.position[s] = Vec3d(a, a + 0.25, a + 0.5);
    p.velocity[s] = Vec3d(-a, 2 * a, 3 * a);
    p.omega[s] = Vec3d(a / 7, a / 11, a / 13);
    p.radius[s] = 1e-3 * a;
    p.target_radius[s] = 2e-3 * a;
  }
  h.record.assign(h.record.size(), detail::GhostRecord{});
  h.write(p, 1);  // one piece: the others' records are left alone
  for (std::size_t m = 0; m < 3; ++m)
    for (std::uint32_t e = h.first[m]; e < h.first[m + 1]; ++e) {
      const detail::GhostRecord& g = h.record[e];
      const std::uint32_t s = h.slot[e];
      if (m != 1) {
        EXPECT_EQ(g.radius, 0.0) << "piece " << m << "'s record written by piece 1";
        continue;
      }
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(g.x[d], p.position[s][d]);
        EXPECT_EQ(g.v[d], p.velocity[s][d]);
        EXPECT_EQ(g.w[d], p.omega[s][d]);
      }
      EXPECT_EQ(g.radius, p.radius[s]);
      EXPECT_EQ(g.target, p.target_radius[s]);
    }
}

}  // namespace
}  // namespace mgcd::dem
