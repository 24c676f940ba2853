#include "mgcd/io/npy.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <system_error>
#include <type_traits>

#include "file_read.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/error.hpp"
#include "pair_order.hpp"

namespace mgcd::io {
namespace fs = std::filesystem;

// The arrays are read and written as raw memory: '<f8' and '<i8' are the host's own layout.
static_assert(std::endian::native == std::endian::little,
              "the .npy reader and writer assume a little-endian host");
static_assert(std::is_trivially_copyable_v<Aabb> && sizeof(Aabb) == 6 * sizeof(double));

namespace {
constexpr std::size_t kChunkRows = std::size_t{1} << 16;

std::string found(const NpyHeader& h) {
  return fmt::format("dtype '{}', shape {}, fortran_order {}", h.descr, shape_string(h.shape),
                     h.fortran_order ? "True" : "False");
}

// Checks the header against the expected dtype and column count; returns the row count after
// checking that the file (of `size` bytes) holds exactly that many rows after the header. Called
// before anything is allocated for the rows, so a header's count can never make a reader
// allocate more than the file holds.
std::uint64_t check_table(std::string_view source, std::uint64_t size, const NpyHeader& h,
                          const char* descr, const char* dtype_name, std::uint64_t columns) {
  if (h.descr != descr || h.fortran_order || h.shape.size() != 2 || h.shape[1] != columns)
    throw Error(
        fmt::format("'{}': expected a {} array ('{}') of shape (N, {}) in C order "
                    "(fortran_order False); found {}",
                    source, dtype_name, descr, columns, found(h)));
  const std::uint64_t rows = h.shape[0];
  const std::uint64_t row_bytes = columns * 8;
  if (rows > (std::numeric_limits<std::uint64_t>::max() - h.data_offset) / row_bytes ||
      rows > std::numeric_limits<std::size_t>::max() / row_bytes)
    throw Error(fmt::format("'{}': shape {} is too large", source, shape_string(h.shape)));
  const std::uint64_t want = h.data_offset + rows * row_bytes;
  if (size < want)
    throw Error(fmt::format("'{}': file is truncated: shape {} needs {} bytes, the file has {}",
                            source, shape_string(h.shape), want, size));
  if (size > want)
    throw Error(fmt::format("'{}': {} unexpected bytes after the {} array", source, size - want,
                            shape_string(h.shape)));
  return rows;
}

std::uint64_t size_of(const fs::path& path) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(fmt::format("cannot stat {}: {}", detail::quoted(path), ec.message()));
  return size;
}

// Rows [base, base + rows) of an int64 (P, 2) array into `pairs` (already sized), each index
// checked to be a box index.
void store_pair_rows(const std::int64_t* v, std::size_t base, std::size_t rows, PairList& pairs,
                     std::string_view source) {
  constexpr std::int64_t kMaxIndex = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t r = 0; r < rows; ++r) {
    const std::int64_t i = v[2 * r], j = v[2 * r + 1];
    if (i < 0 || j < 0 || i >= kMaxIndex || j >= kMaxIndex)
      throw Error(fmt::format("'{}': row {} ({}, {}) is not a pair of box indices", source,
                              base + r, i, j));
    pairs[base + r].i = static_cast<std::uint32_t>(i);
    pairs[base + r].j = static_cast<std::uint32_t>(j);
  }
}

NpyHeader read_header(std::ifstream& in, const fs::path& path) {
  // Preamble: magic (6), version (2), header length (2 bytes in 1.0, 4 in 2.0/3.0).
  std::string head(10, '\0');
  in.read(head.data(), 10);
  head.resize(static_cast<std::size_t>(in.gcount()));
  const int major = head.size() == 10 ? static_cast<unsigned char>(head[6]) : 0;
  if (major == 2 || major == 3) {
    head.resize(12);
    detail::read_exact(in, head.data() + 10, 2, path, ".npy header");
  }
  if (major >= 1 && major <= 3) {
    std::size_t len = 0;
    for (std::size_t k = head.size(); k-- > 8;)
      len = (len << 8) | static_cast<unsigned char>(head[k]);
    if (len > (std::size_t{1} << 24))
      throw Error(
          fmt::format("{}: .npy header length {} is implausibly large", detail::quoted(path), len));
    const std::size_t pre = head.size();
    head.resize(pre + len);
    detail::read_exact(in, head.data() + pre, len, path, ".npy header");
  }
  // Anything malformed (no magic, a bad version) is reported by the parser.
  return parse_npy_header(head, path.string());
}
}  // namespace

NpyHeader read_npy_header(const fs::path& path) {
  std::ifstream in = detail::open_for_reading(path);
  return read_header(in, path);
}

std::vector<Aabb> read_boxes_npy(const fs::path& path) {
  std::ifstream in = detail::open_for_reading(path);
  const NpyHeader h = read_header(in, path);
  const std::uint64_t n = check_table(path.string(), size_of(path), h, "<f8", "float64", 6);
  std::vector<Aabb> boxes(static_cast<std::size_t>(n));
  detail::read_exact(in, boxes.data(), boxes.size() * sizeof(Aabb), path, "box array");
  return boxes;
}

std::vector<Aabb> parse_boxes_npy(std::string_view bytes, std::string_view source) {
  const NpyHeader h = parse_npy_header(bytes, source);
  const std::uint64_t n = check_table(source, bytes.size(), h, "<f8", "float64", 6);
  std::vector<Aabb> boxes(static_cast<std::size_t>(n));
  if (n > 0) std::memcpy(boxes.data(), bytes.data() + h.data_offset, boxes.size() * sizeof(Aabb));
  return boxes;
}

void write_boxes_npy(const fs::path& path, std::span<const Aabb> boxes, bool overwrite) {
  AtomicFile f(path, overwrite);
  const std::uint64_t shape[2] = {boxes.size(), 6};
  f.write(format_npy_header("<f8", shape));
  f.write(boxes.data(), boxes.size_bytes());
  f.commit();
}

PairList read_pairs_npy(const fs::path& path) {
  std::ifstream in = detail::open_for_reading(path);
  const NpyHeader h = read_header(in, path);
  const std::string source = path.string();
  const std::uint64_t n = check_table(source, size_of(path), h, "<i8", "int64", 2);
  PairList pairs(static_cast<std::size_t>(n));
  std::vector<std::int64_t> chunk;
  for (std::size_t base = 0; base < pairs.size(); base += kChunkRows) {
    const std::size_t rows = std::min(kChunkRows, pairs.size() - base);
    chunk.resize(2 * rows);
    detail::read_exact(in, chunk.data(), chunk.size() * sizeof(std::int64_t), path, "pair array");
    store_pair_rows(chunk.data(), base, rows, pairs, source);
  }
  detail::check_pairs_read(pairs, source);
  return pairs;
}

PairList parse_pairs_npy(std::string_view bytes, std::string_view source) {
  const NpyHeader h = parse_npy_header(bytes, source);
  const std::uint64_t n = check_table(source, bytes.size(), h, "<i8", "int64", 2);
  PairList pairs(static_cast<std::size_t>(n));
  std::vector<std::int64_t> chunk;
  for (std::size_t base = 0; base < pairs.size(); base += kChunkRows) {
    const std::size_t rows = std::min(kChunkRows, pairs.size() - base);
    chunk.resize(2 * rows);
    // The array may be unaligned in `bytes`: copied, not cast.
    std::memcpy(chunk.data(), bytes.data() + h.data_offset + 16 * base, 16 * rows);
    store_pair_rows(chunk.data(), base, rows, pairs, source);
  }
  detail::check_pairs_read(pairs, source);
  return pairs;
}

void write_pairs_npy(const fs::path& path, std::span<const Pair> pairs, bool overwrite) {
  std::vector<Pair> storage;
  const std::span<const Pair> sorted = detail::sorted_pairs(pairs, storage);
  AtomicFile f(path, overwrite);
  const std::uint64_t shape[2] = {sorted.size(), 2};
  f.write(format_npy_header("<i8", shape));
  std::vector<std::int64_t> chunk;
  for (std::size_t base = 0; base < sorted.size(); base += kChunkRows) {
    const std::size_t rows = std::min(kChunkRows, sorted.size() - base);
    chunk.resize(2 * rows);
    for (std::size_t r = 0; r < rows; ++r) {
      chunk[2 * r] = sorted[base + r].i;
      chunk[2 * r + 1] = sorted[base + r].j;
    }
    f.write(chunk.data(), chunk.size() * sizeof(std::int64_t));
  }
  f.commit();
}

}  // namespace mgcd::io
