#include "csv_rows.hpp"

#include <fmt/format.h>

#include <limits>
#include <system_error>

namespace mgcd::io::detail {

namespace {
std::string_view trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void bad_field(std::string_view source, std::size_t line, std::string_view name,
                            std::string_view field, const char* why) {
  throw_at(source, line, fmt::format("field '{}': '{}' {}", name, field, why));
}
}  // namespace

void throw_at(std::string_view source, std::size_t line, const std::string& what) {
  throw Error(fmt::format("'{}' line {}: {}", source, line, what));
}

double parse_double_field(std::string_view field, std::string_view source, std::size_t line,
                          std::string_view name) {
  std::string_view s = trim(field);
  if (s.empty()) bad_field(source, line, name, field, "is empty");
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc::result_out_of_range)
    bad_field(source, line, name, field, "is out of the range of a double");
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size())
    bad_field(source, line, name, field, "is not a number");
  return v;
}

std::uint32_t parse_index_field(std::string_view field, std::string_view source, std::size_t line,
                                std::string_view name) {
  const std::string_view s = trim(field);
  if (s.empty()) bad_field(source, line, name, field, "is empty");
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size())
    bad_field(source, line, name, field, "is not a non-negative integer");
  if (v >= std::numeric_limits<std::uint32_t>::max())
    bad_field(source, line, name, field, "is too large for a box index");
  return static_cast<std::uint32_t>(v);
}

}  // namespace mgcd::io::detail
