#include "mgcd/io/csv.hpp"

#include <string>

#include "csv_rows.hpp"
#include "file_read.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "pair_order.hpp"

namespace mgcd::io {
namespace {
constexpr std::string_view kBoxFields[6] = {"xmin", "ymin", "zmin", "xmax", "ymax", "zmax"};
// Text is written in chunks of this size: big enough to amortize stream calls, small enough not
// to double the memory of a large output.
constexpr std::size_t kChunk = std::size_t{1} << 20;

void flush_chunk(AtomicFile& f, std::string& buf, bool force) {
  if (force || buf.size() >= kChunk) {
    f.write(buf);
    buf.clear();
  }
}
}  // namespace

std::vector<Aabb> parse_boxes_csv(std::string_view text, std::string_view source) {
  std::vector<Aabb> boxes;
  // One row is at least 12 bytes ("0,0,0,0,0,0\n"): a cheap upper bound for the reservation.
  boxes.reserve(text.size() / 12);
  detail::for_each_csv_row<6>(
      text, source, kBoxesCsvHeader,
      [&](std::size_t line, std::size_t, const std::array<std::string_view, 6>& f) {
        Aabb b;
        for (int k = 0; k < 3; ++k) {
          b.lo[k] = detail::parse_double_field(f[k], source, line, kBoxFields[k]);
          b.hi[k] = detail::parse_double_field(f[k + 3], source, line, kBoxFields[k + 3]);
        }
        boxes.push_back(b);
      });
  boxes.shrink_to_fit();
  return boxes;
}

std::vector<Aabb> read_boxes_csv(const std::filesystem::path& path) {
  const std::string text = detail::read_all(path);
  return parse_boxes_csv(text, path.string());
}

void write_boxes_csv(const std::filesystem::path& path, std::span<const Aabb> boxes,
                     bool overwrite) {
  AtomicFile f(path, overwrite);
  std::string buf;
  buf.reserve(kChunk + 256);
  buf.append(kBoxesCsvHeader).push_back('\n');
  for (const Aabb& b : boxes) {
    for (int k = 0; k < 6; ++k) {
      detail::append_double(buf, k < 3 ? b.lo[k] : b.hi[k - 3]);
      buf.push_back(k < 5 ? ',' : '\n');
    }
    flush_chunk(f, buf, false);
  }
  flush_chunk(f, buf, true);
  f.commit();
}

PairList parse_pairs_csv(std::string_view text, std::string_view source) {
  PairList pairs;
  detail::for_each_csv_row<2>(
      text, source, kPairsCsvHeader,
      [&](std::size_t line, std::size_t, const std::array<std::string_view, 2>& f) {
        Pair p;
        p.i = detail::parse_index_field(f[0], source, line, "i");
        p.j = detail::parse_index_field(f[1], source, line, "j");
        if (p.i >= p.j) detail::throw_at(source, line, "pair does not have i < j");
        if (!pairs.empty() && pair_key(p) <= pair_key(pairs.back()))
          detail::throw_at(source, line,
                           "pair is out of order or repeated (rows are sorted by i, then j)");
        pairs.push_back(p);
      });
  return pairs;
}

PairList read_pairs_csv(const std::filesystem::path& path) {
  const std::string text = detail::read_all(path);
  return parse_pairs_csv(text, path.string());
}

void write_pairs_csv(const std::filesystem::path& path, std::span<const Pair> pairs,
                     bool overwrite) {
  std::vector<Pair> storage;
  const std::span<const Pair> sorted = detail::sorted_pairs(pairs, storage);
  AtomicFile f(path, overwrite);
  std::string buf;
  buf.reserve(kChunk + 64);
  buf.append(kPairsCsvHeader).push_back('\n');
  for (const Pair& p : sorted) {
    detail::append_uint(buf, p.i);
    buf.push_back(',');
    detail::append_uint(buf, p.j);
    buf.push_back('\n');
    flush_chunk(f, buf, false);
  }
  flush_chunk(f, buf, true);
  f.commit();
}

}  // namespace mgcd::io
