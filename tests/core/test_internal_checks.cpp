// The internal checks: check_output (what MGCD_VALIDATE runs after every call) accepts every
// detector's output and names each kind of broken output; MGCD_ASSERT calls the handler in a
// build with MGCD_ASSERTS and evaluates nothing without.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "mgcd/core/assert.hpp"
#include "mgcd/core/detector.hpp"
#include "mgcd/core/validate.hpp"
#include "mgcd/core/workloads.hpp"

namespace mgcd {
namespace {

namespace wl = workloads;

TEST(CheckOutput, AcceptsEveryDetectorsOutput) {
  for (const wl::Workload& w :
       {wl::scatter(wl::bimodal(40, 8.0, 3000, 1.0), 0.1, 3, {true, true, false}),
        wl::scatter(wl::uniform_sizes(2000, 1.0, 6.0, 4), 0.1, 4)}) {
    for (Method m : {Method::kMultigrid, Method::kMultigridSingleInsert, Method::kSingleGrid,
                     Method::kMultilevelBoxing, Method::kBruteForce}) {
      auto d = make_detector(m);
      PairList out;
      ASSERT_TRUE(d->detect(w.boxes, w.domain, out).ok());
      ASSERT_FALSE(out.empty());
      EXPECT_EQ(check_output(w.boxes, w.domain, out), "") << method_name(m);
    }
  }
}

TEST(CheckOutput, NamesEachKindOfBrokenOutput) {
  const std::vector<Aabb> boxes = {{{0, 0, 0}, {1, 1, 1}},
                                   {{0.5, 0, 0}, {1.5, 1, 1}},
                                   {{1.2, 0, 0}, {2, 1, 1}},
                                   {{5, 5, 5}, {6, 6, 6}}};
  const Domain open = Domain::open();
  const PairList good = {Pair{0, 1, {0, 0, 0}, 0}, Pair{1, 2, {0, 0, 0}, 0}};
  ASSERT_EQ(check_output(boxes, open, good), "");
  auto expect_problem = [&](PairList p, const std::string& needle) {
    const std::string e = check_output(boxes, open, p);
    EXPECT_NE(e.find(needle), std::string::npos) << "got: '" << e << "'";
  };
  expect_problem({good[1], good[0]}, "not in increasing (i, j) order");
  expect_problem({good[0], good[0]}, "not in increasing (i, j) order");  // a repeat
  expect_problem({Pair{1, 0, {0, 0, 0}, 0}}, "needs i < j < n");
  expect_problem({Pair{1, 4, {0, 0, 0}, 0}}, "needs i < j < n");
  expect_problem({Pair{0, 2, {0, 0, 0}, 0}}, "the boxes do not overlap");
  expect_problem({Pair{0, 1, {1, 0, 0}, 0}}, "shift 1 on the open axis x");
  // A periodic pair overlaps only under its recorded image: B moved one period down overlaps A.
  const std::vector<Aabb> wrap = {{{0, 0, 0}, {1, 1, 1}}, {{5.8, 0, 0}, {6.8, 1, 1}}};
  const Domain periodic{{0, 0, 0}, {6.5, 10, 10}, {true, false, false}};
  EXPECT_EQ(check_output(wrap, periodic, {Pair{0, 1, {-1, 0, 0}, 0}}), "");
  EXPECT_NE(check_output(wrap, periodic, {Pair{0, 1, {0, 0, 0}, 0}}).find("do not overlap"),
            std::string::npos);
}

[[noreturn]] void throwing_handler(const char* condition, const std::string& message, const char*,
                                   int) {
  throw std::logic_error(std::string(condition) + ": " + message);
}

TEST(Assert, AFailedCheckCallsTheHandler) {
  if (!asserts_enabled()) GTEST_SKIP() << "MGCD_ASSERTS is off in this build";
  const AssertHandler previous = set_assert_handler(&throwing_handler);
  int evaluated = 0;
  EXPECT_NO_THROW(MGCD_ASSERT(++evaluated == 1, "holds"));
  try {
    MGCD_ASSERT(evaluated == 2, "one evaluation so far");
    ADD_FAILURE() << "MGCD_ASSERT let a false condition through";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("one evaluation so far"), std::string::npos);
  }
  EXPECT_EQ(evaluated, 1);
  set_assert_handler(previous);
}

TEST(Assert, IsCompiledOutWithoutMgcdAsserts) {
  if (asserts_enabled()) GTEST_SKIP() << "MGCD_ASSERTS is on in this build";
  int evaluated = 0;
  MGCD_ASSERT(++evaluated < 0, "never evaluated");
  EXPECT_EQ(evaluated, 0);
}

}  // namespace
}  // namespace mgcd
