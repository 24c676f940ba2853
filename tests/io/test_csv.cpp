#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "mgcd/core/workloads.hpp"
#include "mgcd/io/csv.hpp"
#include "mgcd/io/error.hpp"
#include "scratch_dir.hpp"

namespace {
using mgcd::Aabb;
using mgcd::io::Error;

// What a parse error says, or "" when the text parsed.
std::string parse_error(const std::string& text) {
  try {
    (void)mgcd::io::parse_boxes_csv(text, "in.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::vector<Aabb> awkward_boxes() {
  const double dmin = std::numeric_limits<double>::denorm_min();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Aabb> b = {
      {{0.1, -0.0, 1e-300}, {0.30000000000000004, 1e300, dmin}},
      {{-inf, std::nextafter(1.0, 2.0), 123456789.123456789}, {inf, 2.0 / 3.0, -1e-17}},
      {{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 0.0},
       {std::numeric_limits<double>::min(), 3.141592653589793, 1e23}},
  };
  mgcd::workloads::Rng rng(7);
  for (int k = 0; k < 1000; ++k) {
    Aabb a;
    for (int d = 0; d < 3; ++d) {
      a.lo[d] = rng.uniform(-1e6, 1e6);
      a.hi[d] = a.lo[d] + rng.uniform();
    }
    b.push_back(a);
  }
  return b;
}
}  // namespace

TEST(CsvBoxes, RoundTripIsBitwiseExact) {
  mgcd::test::ScratchDir dir;
  const std::vector<Aabb> boxes = awkward_boxes();
  mgcd::io::write_boxes_csv(dir / "b.csv", boxes, false);
  const std::vector<Aabb> back = mgcd::io::read_boxes_csv(dir / "b.csv");
  ASSERT_EQ(back.size(), boxes.size());
  EXPECT_EQ(std::memcmp(back.data(), boxes.data(), boxes.size() * sizeof(Aabb)), 0);
  EXPECT_TRUE(std::signbit(back[0].lo[1]));  // -0.0 stays negative
  EXPECT_EQ(mgcd::test::read_file(dir / "b.csv").substr(0, 30), "xmin,ymin,zmin,xmax,ymax,zmax\n");
}

TEST(CsvBoxes, NanIsReadSoThatTheDetectorCanNameTheBox) {
  const auto b = mgcd::io::parse_boxes_csv("xmin,ymin,zmin,xmax,ymax,zmax\n0,nan,0,1,1,1\n", "x");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(std::isnan(b[0].lo[1]));
}

TEST(CsvBoxes, AcceptsCrlfBomBlanksAndTrailingBlankLines) {
  const auto b = mgcd::io::parse_boxes_csv(
      "\xEF\xBB\xBFxmin,ymin,zmin,xmax,ymax,zmax\r\n1, 2 ,+3,4,5,6\r\n-1,-2,-3,0,0,0.5\r\n\r\n \n",
      "crlf.csv");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].lo, (mgcd::Vec3{1, 2, 3}));
  EXPECT_EQ(b[0].hi, (mgcd::Vec3{4, 5, 6}));
  EXPECT_EQ(b[1].hi[2], 0.5);
  // No newline at the end of the last row, and a header-only file (no boxes).
  EXPECT_EQ(mgcd::io::parse_boxes_csv("xmin,ymin,zmin,xmax,ymax,zmax\n0,0,0,1,1,1", "x").size(),
            1u);
  EXPECT_TRUE(mgcd::io::parse_boxes_csv("xmin,ymin,zmin,xmax,ymax,zmax\r\n", "x").empty());
}

TEST(CsvBoxes, BadHeaderNamesLineOne) {
  const std::string e = parse_error("x,y,z,X,Y,Z\n0,0,0,1,1,1\n");
  EXPECT_NE(e.find("'in.csv' line 1"), std::string::npos) << e;
  EXPECT_NE(e.find("header must be 'xmin,ymin,zmin,xmax,ymax,zmax'"), std::string::npos) << e;
  EXPECT_NE(e.find("found 'x,y,z,X,Y,Z'"), std::string::npos) << e;
  EXPECT_NE(parse_error("").find("empty file"), std::string::npos);
  EXPECT_NE(parse_error("xmin,ymin,zmin,xmax,ymax\n").find("line 1"), std::string::npos);
}

TEST(CsvBoxes, WrongFieldCountNamesTheLine) {
  const std::string h = "xmin,ymin,zmin,xmax,ymax,zmax\n";
  std::string e = parse_error(h + "0,0,0,1,1,1\n0,0,0,1,1\n");
  EXPECT_NE(e.find("line 3: expected 6 fields, found 5"), std::string::npos) << e;
  e = parse_error(h + "0,0,0,1,1,1,7\n");
  EXPECT_NE(e.find("line 2: expected 6 fields, found 7"), std::string::npos) << e;
}

TEST(CsvBoxes, NonNumberNamesLineFieldAndValue) {
  const std::string h = "xmin,ymin,zmin,xmax,ymax,zmax\n";
  std::string e = parse_error(h + "0,0,0,1,1,1\n0,0,0,1,1,1\n0,0,abc,1,1,1\n");
  EXPECT_NE(e.find("'in.csv' line 4: field 'zmin': 'abc' is not a number"), std::string::npos) << e;
  e = parse_error(h + "0,0,0,1,1e999,1\n");
  EXPECT_NE(e.find("line 2: field 'ymax'"), std::string::npos) << e;
  EXPECT_NE(e.find("out of the range"), std::string::npos) << e;
  e = parse_error(h + "0,0,0,1,,1\n");
  EXPECT_NE(e.find("line 2: field 'ymax': '' is empty"), std::string::npos) << e;
  e = parse_error(h + "0,0,0,1.5x,1,1\n");
  EXPECT_NE(e.find("field 'xmax': '1.5x' is not a number"), std::string::npos) << e;
}

TEST(CsvBoxes, BlankLineInsideTheDataIsAnError) {
  const std::string e = parse_error("xmin,ymin,zmin,xmax,ymax,zmax\n0,0,0,1,1,1\n\n0,0,0,1,1,1\n");
  EXPECT_NE(e.find("line 3: blank line inside the data"), std::string::npos) << e;
}

TEST(CsvBoxes, MissingFileNamesTheFile) {
  mgcd::test::ScratchDir dir;
  try {
    (void)mgcd::io::read_boxes_csv(dir / "missing.csv");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

TEST(CsvPairs, RoundTripSortsAndChecks) {
  mgcd::test::ScratchDir dir;
  const mgcd::PairList unsorted = {{5, 9, {0, 0, 0}, 0},
                                   {0, 7, {1, 0, 0}, 0},
                                   {0, 3, {0, 0, 0}, 0},
                                   {4294967293u, 4294967294u, {}, 0}};
  mgcd::io::write_pairs_csv(dir / "p.csv", unsorted, false);
  EXPECT_EQ(mgcd::test::read_file(dir / "p.csv"), "i,j\n0,3\n0,7\n5,9\n4294967293,4294967294\n");
  const mgcd::PairList back = mgcd::io::read_pairs_csv(dir / "p.csv");
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back[1].i, 0u);
  EXPECT_EQ(back[1].j, 7u);
  EXPECT_EQ(back[1].shift, (std::array<std::int8_t, 3>{0, 0, 0}));  // files hold no shifts
}

TEST(CsvPairs, RejectsBadPairs) {
  mgcd::test::ScratchDir dir;
  EXPECT_THROW(mgcd::io::write_pairs_csv(dir / "p.csv", mgcd::PairList{{3, 3, {}, 0}}, false),
               Error);
  EXPECT_THROW(
      mgcd::io::write_pairs_csv(dir / "p.csv", mgcd::PairList{{1, 3, {}, 0}, {1, 3, {}, 0}}, false),
      Error);
  EXPECT_TRUE(dir.entries().empty());
  auto msg = [](const std::string& text) {
    try {
      (void)mgcd::io::parse_pairs_csv(text, "p.csv");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg("i,j\n0,1\n2,1\n").find("line 3: pair does not have i < j"), std::string::npos);
  EXPECT_NE(msg("i,j\n0,2\n0,1\n").find("line 3: pair is out of order"), std::string::npos);
  EXPECT_NE(msg("i,j\n0,-1\n").find("line 2: field 'j': '-1'"), std::string::npos);
  EXPECT_NE(msg("a,b\n").find("line 1: header must be 'i,j'"), std::string::npos);
}
