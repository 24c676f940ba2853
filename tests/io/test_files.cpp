#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mgcd/io/error.hpp"
#include "mgcd/io/files.hpp"
#include "scratch_dir.hpp"

TEST(Files, FormatFollowsTheExtension) {
  EXPECT_EQ(mgcd::io::format_of("a/b.csv"), mgcd::io::FileFormat::kCsv);
  EXPECT_EQ(mgcd::io::format_of("B.NPY"), mgcd::io::FileFormat::kNpy);
  try {
    (void)mgcd::io::format_of("pairs.txt");
    FAIL() << "no error";
  } catch (const mgcd::io::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'pairs.txt': unknown file type '.txt'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)mgcd::io::format_of("noext"), mgcd::io::Error);
}

TEST(Files, BoxesAndPairsByExtension) {
  mgcd::test::ScratchDir dir;
  const std::vector<mgcd::Aabb> boxes = {{{0, 0, 0}, {1, 1, 1}}, {{0.5, 0.5, 0.5}, {2, 2, 2}}};
  const mgcd::PairList pairs = {{0, 1, {}, 0}};
  for (const char* ext : {".csv", ".npy"}) {
    const std::string b = std::string("b") + ext, p = std::string("p") + ext;
    mgcd::io::write_boxes(dir / b, boxes, false);
    mgcd::io::write_pairs(dir / p, pairs, false);
    const auto back = mgcd::io::read_boxes(dir / b);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[1].lo, boxes[1].lo);
    EXPECT_EQ(back[1].hi, boxes[1].hi);
    EXPECT_EQ(mgcd::io::read_pairs(dir / p), pairs);
  }
  // The content decides nothing: a CSV named .npy is not read as CSV.
  mgcd::test::write_file(dir / "csv.npy", "xmin,ymin,zmin,xmax,ymax,zmax\n");
  EXPECT_THROW((void)mgcd::io::read_boxes(dir / "csv.npy"), mgcd::io::Error);
}
