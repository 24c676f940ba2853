#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "mgcd/io/error.hpp"
#include "mgcd/io/npy.hpp"
#include "scratch_dir.hpp"

namespace {
using mgcd::Aabb;
using mgcd::io::Error;

// A .npy file as NumPy lays it out: version 1.0 (or 2.0), dict padded to 64 bytes.
std::string npy_file(const std::string& dict, const std::string& data, int major = 1) {
  const std::size_t pre = major == 1 ? 10 : 12;
  std::string d = dict;
  while ((pre + d.size() + 1) % 64 != 0) d.push_back(' ');
  d.push_back('\n');
  std::string out("\x93NUMPY", 6);
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  const std::size_t n = d.size();
  out.push_back(static_cast<char>(n & 0xFF));
  out.push_back(static_cast<char>((n >> 8) & 0xFF));
  if (major != 1) {
    out.push_back('\0');
    out.push_back('\0');
  }
  return out + d + data;
}

std::string box_bytes(std::size_t n) {
  std::string s(n * 48, '\0');
  for (std::size_t k = 0; k < n * 6; ++k) {
    const double v = static_cast<double>(k) * 0.25;
    std::memcpy(s.data() + 8 * k, &v, 8);
  }
  return s;
}

std::string read_error(const std::filesystem::path& p) {
  try {
    (void)mgcd::io::read_boxes_npy(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(NpyBoxes, RoundTripIsBitwiseExactAndLaidOutAsNumPyDoes) {
  mgcd::test::ScratchDir dir;
  std::vector<Aabb> boxes(1000);
  for (std::size_t k = 0; k < boxes.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      boxes[k].lo[d] = 1.0 / static_cast<double>(k + d + 1);
      boxes[k].hi[d] = boxes[k].lo[d] + 1e-9 * static_cast<double>(k);
    }
  boxes[3].lo[0] = -0.0;
  mgcd::io::write_boxes_npy(dir / "b.npy", boxes, false);
  const std::string bytes = mgcd::test::read_file(dir / "b.npy");
  const std::string head =
      "\x93NUMPY\x01\x00v\x00{'descr': '<f8', 'fortran_order': False, 'shape': (1000, 6), }";
  ASSERT_GE(bytes.size(), 128u);
  EXPECT_EQ(bytes.substr(0, head.size()), head);
  EXPECT_EQ(bytes[127], '\n');
  EXPECT_EQ(bytes.size(), 128u + 1000u * 48u);
  const std::vector<Aabb> back = mgcd::io::read_boxes_npy(dir / "b.npy");
  ASSERT_EQ(back.size(), boxes.size());
  EXPECT_EQ(std::memcmp(back.data(), boxes.data(), boxes.size() * sizeof(Aabb)), 0);
  EXPECT_TRUE(mgcd::io::read_boxes_npy([&] {
                mgcd::io::write_boxes_npy(dir / "empty.npy", {}, false);
                return dir / "empty.npy";
              }())
                  .empty());
}

TEST(NpyBoxes, ReadsVersion2AndOtherLiteralSpellings) {
  mgcd::test::ScratchDir dir;
  mgcd::test::write_file(
      dir / "v2.npy",
      npy_file("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 6), }", box_bytes(2), 2));
  EXPECT_EQ(mgcd::io::read_boxes_npy(dir / "v2.npy").size(), 2u);
  // Python 2 era long suffixes, double quotes, keys in another order, no trailing comma.
  mgcd::test::write_file(dir / "py2.npy",
                         npy_file("{\"shape\": (3L, 6L), \"fortran_order\": False, \"descr\": "
                                  "\"<f8\"}",
                                  box_bytes(3)));
  const auto b = mgcd::io::read_boxes_npy(dir / "py2.npy");
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[2].hi[2], 17 * 0.25);
}

TEST(NpyBoxes, RejectsWrongDtypeShapeOrOrderSayingWhatItFound) {
  mgcd::test::ScratchDir dir;
  struct Case {
    const char* dict;
    std::size_t bytes;
    const char* found;
  } cases[] = {
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 6), }", 48,
       "found dtype '<f4', shape (2, 6), fortran_order False"},
      {"{'descr': '>f8', 'fortran_order': False, 'shape': (2, 6), }", 96,
       "found dtype '>f8', shape (2, 6), fortran_order False"},
      {"{'descr': '<f8', 'fortran_order': True, 'shape': (2, 6), }", 96,
       "found dtype '<f8', shape (2, 6), fortran_order True"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (12,), }", 96,
       "found dtype '<f8', shape (12,), fortran_order False"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (6, 2), }", 96,
       "found dtype '<f8', shape (6, 2), fortran_order False"},
      {"{'descr': '<i8', 'fortran_order': False, 'shape': (2, 6, 1), }", 96,
       "found dtype '<i8', shape (2, 6, 1), fortran_order False"},
  };
  for (const Case& c : cases) {
    mgcd::test::write_file(dir / "bad.npy", npy_file(c.dict, std::string(c.bytes, '\0')));
    const std::string e = read_error(dir / "bad.npy");
    EXPECT_NE(e.find("expected a float64 array ('<f8') of shape (N, 6) in C order"),
              std::string::npos)
        << e;
    EXPECT_NE(e.find(c.found), std::string::npos) << e;
  }
}

TEST(NpyBoxes, RejectsMalformedFiles) {
  mgcd::test::ScratchDir dir;
  const std::string ok = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 6), }";
  struct Case {
    std::string bytes;
    const char* says;
  } cases[] = {
      {npy_file(ok, box_bytes(1)), "file is truncated: shape (2, 6) needs"},
      {npy_file(ok, box_bytes(3)), "48 unexpected bytes after the (2, 6) array"},
      {"xmin,ymin,zmin,xmax,ymax,zmax\n", "not a .npy file"},
      {std::string("\x93NUMPY\x04\x00\x10\x00", 10), "unsupported .npy format version 4.0"},
      {npy_file(ok, "").substr(0, 40), "truncated"},
      {npy_file("{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (2,), }", ""),
       "structured dtypes"},
      {npy_file("{'descr': '<f8', 'shape': (2, 6), }", box_bytes(2)),
       "must have 'descr', 'fortran_order' and 'shape'"},
      {npy_file("{'descr': '<f8', 'fortran_order': no, 'shape': (2, 6), }", box_bytes(2)),
       "'fortran_order' must be True or False"},
      {npy_file("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 6), 'x': 1}", ""),
       "unexpected key 'x'"},
      {npy_file("{'descr': '<f8', 'fortran_order': False, 'shape': (2, -6), }", ""),
       "'shape' must hold non-negative integers"},
  };
  for (const Case& c : cases) {
    mgcd::test::write_file(dir / "bad.npy", c.bytes);
    const std::string e = read_error(dir / "bad.npy");
    EXPECT_NE(e.find(c.says), std::string::npos) << "expected '" << c.says << "' in: " << e;
    EXPECT_NE(e.find("bad.npy"), std::string::npos) << e;
  }
}

TEST(NpyPairs, RoundTripAsInt64) {
  mgcd::test::ScratchDir dir;
  const mgcd::PairList pairs = {{2, 3, {}, 0}, {0, 1, {}, 0}, {0, 4294967294u, {}, 0}};
  mgcd::io::write_pairs_npy(dir / "p.npy", pairs, false);
  const std::string bytes = mgcd::test::read_file(dir / "p.npy");
  EXPECT_NE(bytes.find("'descr': '<i8', 'fortran_order': False, 'shape': (3, 2)"),
            std::string::npos);
  ASSERT_EQ(bytes.size(), 128u + 3u * 16u);
  std::int64_t v[6];
  std::memcpy(v, bytes.data() + 128, sizeof v);
  EXPECT_EQ(v[0], 0);
  EXPECT_EQ(v[1], 1);
  EXPECT_EQ(v[2], 0);
  EXPECT_EQ(v[3], 4294967294);
  EXPECT_EQ(v[4], 2);
  EXPECT_EQ(v[5], 3);
  const mgcd::PairList back = mgcd::io::read_pairs_npy(dir / "p.npy");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].j, 4294967294u);
  EXPECT_EQ(back[2].i, 2u);
}

TEST(NpyPairs, RejectsNegativeOrUnsortedIndices) {
  mgcd::test::ScratchDir dir;
  auto file = [](std::vector<std::int64_t> v) {
    std::string data(v.size() * 8, '\0');
    std::memcpy(data.data(), v.data(), data.size());
    return npy_file("{'descr': '<i8', 'fortran_order': False, 'shape': (" +
                        std::to_string(v.size() / 2) + ", 2), }",
                    data);
  };
  auto error = [&](std::vector<std::int64_t> v) {
    mgcd::test::write_file(dir / "p.npy", file(std::move(v)));
    try {
      (void)mgcd::io::read_pairs_npy(dir / "p.npy");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error({0, 1, 1, 2}), "");
  EXPECT_NE(error({0, 1, -1, 2}).find("row 1 (-1, 2) is not a pair of box indices"),
            std::string::npos);
  EXPECT_NE(error({1, 2, 0, 1}).find("out of order"), std::string::npos);
  EXPECT_NE(error({2, 1}).find("does not have i < j"), std::string::npos);
}

TEST(NpyHeader, FormatsShapesAsPythonDoes) {
  const std::uint64_t s2[2] = {7, 6}, s1[1] = {7};
  EXPECT_EQ(mgcd::io::shape_string(s2), "(7, 6)");
  EXPECT_EQ(mgcd::io::shape_string(s1), "(7,)");
  EXPECT_EQ(mgcd::io::shape_string({}), "()");
  const std::string h = mgcd::io::format_npy_header("<f8", s2);
  EXPECT_EQ(h.size() % 64, 0u);
  const mgcd::io::NpyHeader parsed = mgcd::io::parse_npy_header(h, "x");
  EXPECT_EQ(parsed.descr, "<f8");
  EXPECT_FALSE(parsed.fortran_order);
  EXPECT_EQ(parsed.shape, (std::vector<std::uint64_t>{7, 6}));
  EXPECT_EQ(parsed.data_offset, h.size());
}

TEST(NpyInMemory, ReadsWhatTheFileReadersRead) {
  mgcd::test::ScratchDir dir;
  const std::string boxes =
      npy_file("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 6), }", box_bytes(3));
  mgcd::test::write_file(dir / "b.npy", boxes);
  const std::vector<Aabb> a = mgcd::io::read_boxes_npy(dir / "b.npy");
  const std::vector<Aabb> b = mgcd::io::parse_boxes_npy(boxes, "b.npy");
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), 3 * sizeof(Aabb)), 0);
  std::string pairs = npy_file("{'descr': '<i8', 'fortran_order': False, 'shape': (2, 2), }",
                               std::string(32, '\0'));
  const std::int64_t ij[4] = {0, 5, 2, 3};
  std::memcpy(pairs.data() + pairs.size() - 32, ij, 32);
  const mgcd::PairList p = mgcd::io::parse_pairs_npy(pairs, "p.npy");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].i, 2u);
  EXPECT_EQ(p[1].j, 3u);
  // A declared shape larger than the bytes present is refused before anything is allocated.
  try {
    (void)mgcd::io::parse_boxes_npy(
        npy_file("{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000000, 6), }", ""),
        "big.npy");
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'big.npy': file is truncated"), std::string::npos)
        << e.what();
  }
}
