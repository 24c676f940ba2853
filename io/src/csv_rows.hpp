#pragma once
// Internal: the line/field walker shared by the CSV readers, and number fields that convert
// with messages naming the file, the line and the field.

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "mgcd/io/error.hpp"

namespace mgcd::io::detail {

/// Throws Error "source:line: what".
[[noreturn]] void throw_at(std::string_view source, std::size_t line, const std::string& what);

/// Parses a field as a double: optional surrounding blanks and leading '+', then the whole rest
/// must be a number ("nan" and "inf" included: rejecting those is the detector's business, so
/// that its message can name the box).
[[nodiscard]] double parse_double_field(std::string_view field, std::string_view source,
                                        std::size_t line, std::string_view name);
/// Parses a field as an index in [0, 2^32 - 1).
[[nodiscard]] std::uint32_t parse_index_field(std::string_view field, std::string_view source,
                                              std::size_t line, std::string_view name);

/// Walks `text` as CSV: line 1 must be exactly `header` (a UTF-8 byte order mark and CRLF line
/// ends are accepted); every further line is a data row of exactly N comma-separated fields.
/// Blank lines are allowed only at the end. Calls on_row(line, row, fields) with the 1-based
/// line number and the 0-based data row number.
template <std::size_t N, class F>
void for_each_csv_row(std::string_view text, std::string_view source, std::string_view header,
                      F&& on_row) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::size_t pos = 0, line = 0, row = 0, first_blank = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view s = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    if (line == 1) {
      if (s != header)
        throw_at(source, line, fmt::format("header must be '{}', found '{}'", header, s));
      continue;
    }
    if (s.find_first_not_of(" \t") == std::string_view::npos) {
      if (first_blank == 0) first_blank = line;
      continue;
    }
    if (first_blank != 0)
      throw_at(source, first_blank,
               fmt::format("blank line inside the data (rows follow on line {})", line));
    std::array<std::string_view, N> fields;
    std::size_t count = 0, start = 0;
    for (;;) {
      const std::size_t comma = s.find(',', start);
      const std::string_view f =
          s.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
      if (count < N) fields[count] = f;
      ++count;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (count != N) throw_at(source, line, fmt::format("expected {} fields, found {}", N, count));
    on_row(line, row, fields);
    ++row;
  }
  if (line == 0) throw_at(source, 1, fmt::format("empty file (expected the header '{}')", header));
}

/// Appends the shortest text that reads back as exactly `v` (std::to_chars round trip).
inline void append_double(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
inline void append_uint(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace mgcd::io::detail
