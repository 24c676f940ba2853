// Bad input is an error that names the problem and the first bad box; never a crash or a hang.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mgcd/core/detector.hpp"
#include "mgcd/core/validate.hpp"

namespace mgcd {
namespace {

std::vector<Aabb> good(std::size_t n) {
  std::vector<Aabb> v;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i % 10), y = static_cast<double>(i / 10 % 10);
    v.push_back(Aabb{{x, y, 0.5}, {x + 0.9, y + 0.9, 1.4}});
  }
  return v;
}

const Method kAll[] = {Method::kMultigrid, Method::kMultigridSingleInsert, Method::kSingleGrid,
                       Method::kMultilevelBoxing, Method::kBruteForce};

void expect_error(std::span<const Aabb> boxes, const Domain& d, StatusCode code,
                  std::size_t index, const std::string& needle) {
  for (Method m : kAll) {
    auto det = make_detector(m);
    PairList out{Pair{1, 2, {0, 0, 0}, 0}};
    const Status st = det->detect(boxes, d, out);
    EXPECT_EQ(st.code, code) << method_name(m) << ": " << st.message;
    EXPECT_EQ(st.index, index) << method_name(m);
    EXPECT_NE(st.message.find(needle), std::string::npos) << st.message;
    EXPECT_TRUE(out.empty()) << "no partial output on error";
  }
}

TEST(Validate, NaNNamesTheFirstBadIndex) {
  auto v = good(500);
  v[377].lo[1] = std::numeric_limits<double>::quiet_NaN();
  v[412].hi[2] = std::numeric_limits<double>::quiet_NaN();
  expect_error(v, Domain::open(), StatusCode::kInvalidBox, 377, "box 377");
}

TEST(Validate, Infinity) {
  auto v = good(50);
  v[3].hi[0] = std::numeric_limits<double>::infinity();
  expect_error(v, Domain::open(), StatusCode::kInvalidBox, 3, "non-finite");
}

// Found by fuzzing (tests/fuzz/fuzz_checkpoint.cpp: a resealed checkpoint with positions near
// the largest double): finite coordinates whose box side or span overflows to infinity made
// the grid's cell arithmetic NaN (UBSan: NaN converted to an integer in make_geometry), or its
// cell-doubling loop endless. Coordinates beyond 2^500 are now an error.
TEST(Validate, CoordinatesBeyondTheLimitAreAnError) {
  auto v = good(60);
  v[7].lo[0] = -1.0e308;
  v[7].hi[0] = 1.0e308;  // a finite box whose side is infinite
  expect_error(v, Domain::open(), StatusCode::kInvalidBox, 7, "box 7: coordinate beyond");
  auto w = good(60);
  w[20].lo[1] = 1.0e300;  // far apart: the boxes' span overflows
  w[20].hi[1] = 1.0e300;
  w[21].lo[1] = -1.0e300;
  w[21].hi[1] = -1.0e300;
  expect_error(w, Domain::open(), StatusCode::kInvalidBox, 20, "on axis y");
  auto u = good(60);
  u[0].hi[2] = kMaxCoordinate;  // the limit itself is allowed
  PairList want;
  ASSERT_TRUE(make_detector(Method::kBruteForce)->detect(u, Domain::open(), want).ok());
  for (Method m : kAll) {
    PairList out;
    const Status st = make_detector(m)->detect(u, Domain::open(), out);
    if (m == Method::kMultilevelBoxing && st.code == StatusCode::kResourceLimit) continue;
    EXPECT_TRUE(st.ok()) << method_name(m) << ": " << st.message;
    EXPECT_EQ(out, want) << method_name(m);
  }
  Domain d{{-1.0e300, 0, 0}, {1.0e300, 10, 10}, {true, false, false}};
  expect_error(good(5), d, StatusCode::kInvalidDomain, 0, "within +-2^500");
}

TEST(Validate, LoGreaterThanHi) {
  auto v = good(50);
  v[49].lo[2] = 2.0;
  expect_error(v, Domain::open(), StatusCode::kInvalidBox, 49, "lo > hi on axis z");
}

TEST(Validate, PeriodicBoxNotShorterThanHalfThePeriod) {
  auto v = good(100);
  v[10].hi[0] = v[10].lo[0] + 5.0;  // period 10: must be < 5
  expect_error(v, Domain{{0, 0, 0}, {10, 10, 10}, {true, false, false}}, StatusCode::kBoxTooLarge,
               10, "half the period");
  // The same box is fine on an open axis.
  auto det = make_detector(Method::kMultigrid);
  PairList out;
  EXPECT_TRUE(det->detect(v, Domain{{0, 0, 0}, {10, 10, 10}, {false, true, false}}, out).ok());
}

TEST(Validate, CentreTooManyPeriodsAway) {
  auto v = good(20);
  v[7].lo[1] += 1000.0;
  v[7].hi[1] += 1000.0;
  expect_error(v, Domain{{0, 0, 0}, {10, 10, 10}, {false, true, false}},
               StatusCode::kShiftOverflow, 7, "periods");
}

TEST(Validate, BadPeriodicDomain) {
  auto v = good(5);
  for (Method m : kAll) {
    PairList out;
    const Status st =
        make_detector(m)->detect(v, Domain{{0, 0, 0}, {0, 10, 10}, {true, false, false}}, out);
    EXPECT_EQ(st.code, StatusCode::kInvalidDomain) << method_name(m);
    EXPECT_NE(st.message.find("axis x"), std::string::npos) << st.message;
  }
}

TEST(Validate, BadLevelPlanOptions) {
  auto v = good(30);
  DetectorOptions bad_ratio;
  bad_ratio.plan.ratio = 1.0;
  DetectorOptions not_decreasing;
  not_decreasing.plan.thresholds = {4.0, 2.0, 3.0};
  DetectorOptions negative;
  negative.plan.thresholds = {-1.0};
  for (const auto& opt : {bad_ratio, not_decreasing, negative}) {
    for (Method m : {Method::kMultigrid, Method::kMultigridSingleInsert, Method::kMultilevelBoxing}) {
      PairList out;
      const Status st = make_detector(m, opt)->detect(v, Domain::open(), out);
      EXPECT_EQ(st.code, StatusCode::kInvalidOptions) << method_name(m) << " " << st.message;
      EXPECT_FALSE(st.message.empty());
    }
  }
}

TEST(Validate, GoodInputPasses) {
  auto v = good(100);
  EXPECT_TRUE(validate_input(v, Domain::open()).ok());
  EXPECT_TRUE(validate_input({}, Domain::open()).ok());
}

}  // namespace
}  // namespace mgcd
