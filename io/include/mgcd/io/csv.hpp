#pragma once
/// Boxes and pairs as CSV text.
///
/// Boxes: header exactly `xmin,ymin,zmin,xmax,ymax,zmax`, one box per row; the box index is the
/// data row number from 0. Pairs: header `i,j`, one pair per row, sorted by i then j, i < j.
/// Readers accept CRLF line ends, a UTF-8 byte order mark and blank lines at the end; anything
/// else malformed is an Error naming the file, the line and the bad field and value. Numbers are
/// written as the shortest text that reads back bitwise equal (std::to_chars), so a write then a
/// read round-trips exactly. Writers are atomic (see atomic_file.hpp).

#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"

namespace mgcd::io {

inline constexpr std::string_view kBoxesCsvHeader = "xmin,ymin,zmin,xmax,ymax,zmax";
inline constexpr std::string_view kPairsCsvHeader = "i,j";

/// Parses CSV text; `source` names it in error messages (usually the file name).
[[nodiscard]] std::vector<Aabb> parse_boxes_csv(std::string_view text, std::string_view source);
[[nodiscard]] std::vector<Aabb> read_boxes_csv(const std::filesystem::path& path);
void write_boxes_csv(const std::filesystem::path& path, std::span<const Aabb> boxes,
                     bool overwrite);

/// Pairs read back have a zero shift (the file holds indices only). Rows must be sorted with
/// i < j and no repeats, as the writer makes them.
[[nodiscard]] PairList parse_pairs_csv(std::string_view text, std::string_view source);
[[nodiscard]] PairList read_pairs_csv(const std::filesystem::path& path);
/// Writes (i, j) sorted by i then j (sorting a copy when `pairs` is not already sorted). Throws
/// Error, writing nothing, when some pair has i >= j.
void write_pairs_csv(const std::filesystem::path& path, std::span<const Pair> pairs,
                     bool overwrite);

}  // namespace mgcd::io
