#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mgcd/io/domain_text.hpp"
#include "mgcd/io/error.hpp"

namespace {
std::string domain_error(const std::string& text) {
  try {
    (void)mgcd::io::parse_domain_bounds(text);
  } catch (const mgcd::io::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(DomainText, BoundsRoundTripBitwise) {
  mgcd::Domain d;
  d.lo = {-0.1, 0.0, 1e-300};
  d.hi = {0.30000000000000004, 347.5306422921849, 1e300};
  const std::string s = mgcd::io::domain_bounds_string(d);
  EXPECT_EQ(s, "-0.1,0,1e-300,0.30000000000000004,347.5306422921849,1e+300");
  const mgcd::Domain back = mgcd::io::parse_domain_bounds(s);
  EXPECT_EQ(back.lo, d.lo);
  EXPECT_EQ(back.hi, d.hi);
  EXPECT_FALSE(back.any_periodic());
  EXPECT_EQ(mgcd::io::parse_domain_bounds(" 0, 0 ,0,+1,1,1").hi[0], 1.0);
}

TEST(DomainText, BadBoundsSayWhatIsWrong) {
  EXPECT_NE(domain_error("0,0,0,1,1").find("six comma-separated numbers"), std::string::npos);
  EXPECT_NE(domain_error("0,0,0,1,1,1,1").find("six comma-separated numbers"), std::string::npos);
  EXPECT_NE(domain_error("0,0,zero,1,1,1").find("zmin 'zero' is not a finite number"),
            std::string::npos);
  EXPECT_NE(domain_error("0,0,0,nan,1,1").find("xmax 'nan' is not a finite number"),
            std::string::npos);
  EXPECT_NE(domain_error("0,0,0,1,,1").find("ymax '' is not a finite number"), std::string::npos);
  EXPECT_NE(domain_error("0,2,0,1,1,1").find("ymin > ymax"), std::string::npos);
  EXPECT_EQ(domain_error("0,1,0,1,1,1"), "");  // a flat (2D) domain is fine
}

TEST(DomainText, PeriodicAxes) {
  EXPECT_EQ(mgcd::io::parse_axes("xy"), (std::array<bool, 3>{true, true, false}));
  EXPECT_EQ(mgcd::io::parse_axes("zx"), (std::array<bool, 3>{true, false, true}));
  EXPECT_EQ(mgcd::io::parse_axes("xyz"), (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(mgcd::io::axes_string({false, true, true}), "yz");
  EXPECT_THROW((void)mgcd::io::parse_axes(""), mgcd::io::Error);
  EXPECT_THROW((void)mgcd::io::parse_axes("xx"), mgcd::io::Error);
  EXPECT_THROW((void)mgcd::io::parse_axes("xw"), mgcd::io::Error);
  EXPECT_THROW((void)mgcd::io::parse_axes("X"), mgcd::io::Error);
}
