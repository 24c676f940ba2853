#pragma once
// Shared by the end-to-end tests: the programs, the oracle, and the check every failure must
// pass (exit code 2, exactly one line on stderr starting "<program>: error: ").

#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mgcd/core/detector.hpp"
#include "run_program.hpp"
#include "scratch_dir.hpp"

namespace mgcd::test {

inline const std::string kDetect = MGCD_DETECT_EXE;
inline const std::string kBoxes = MGCD_BOXES_EXE;

/// Concatenation that GCC 12 does not falsely flag (-Wrestrict on "literal" + std::string).
inline std::string cat(std::initializer_list<std::string_view> parts) {
  std::string s;
  for (std::string_view p : parts) s.append(p);
  return s;
}

using IndexPairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

inline IndexPairs indices(const PairList& pairs) {
  IndexPairs out;
  out.reserve(pairs.size());
  for (const Pair& p : pairs) out.emplace_back(p.i, p.j);
  return out;
}

/// The brute-force oracle, in this process.
inline IndexPairs oracle(const std::vector<Aabb>& boxes, const Domain& domain) {
  auto brute = make_detector(Method::kBruteForce);
  PairList pairs;
  const Status s = brute->detect(boxes, domain, pairs);
  EXPECT_TRUE(s.ok()) << s.message;
  return indices(pairs);
}

/// A failed run: exit code 2, one line "program: error: ..." containing `says`.
inline void expect_clean_failure(const ProgramResult& r, const std::string& program,
                                 const std::string& says) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string prefix = program + ": error: ";
  EXPECT_EQ(r.err.compare(0, prefix.size(), prefix), 0) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_NE(r.err.find(says), std::string::npos) << "expected '" << says << "' in: " << r.err;
}

}  // namespace mgcd::test
