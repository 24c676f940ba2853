#include "mgcd/io/domain_text.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <system_error>

#include "csv_rows.hpp"
#include "mgcd/io/error.hpp"

namespace mgcd::io {
namespace {
constexpr const char* kNames[6] = {"xmin", "ymin", "zmin", "xmax", "ymax", "zmax"};
constexpr const char* kForm = " (expected xmin,ymin,zmin,xmax,ymax,zmax)";
}  // namespace

Domain parse_domain_bounds(std::string_view text) {
  double v[6];
  std::size_t start = 0;
  for (int k = 0; k < 6; ++k) {
    const std::size_t comma = text.find(',', start);
    if ((comma == std::string_view::npos) != (k == 5))
      throw Error(fmt::format("domain '{}' must be six comma-separated numbers{}", text, kForm));
    std::string_view f = text.substr(start, k == 5 ? std::string_view::npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
    if (!f.empty() && f.front() == '+') f.remove_prefix(1);
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v[k]);
    if (f.empty() || r.ec != std::errc{} || r.ptr != f.data() + f.size() || !std::isfinite(v[k]))
      throw Error(
          fmt::format("domain '{}': {} '{}' is not a finite number{}", text, kNames[k], f, kForm));
    start = comma + 1;
  }
  Domain d;
  for (int k = 0; k < 3; ++k) {
    d.lo[k] = v[k];
    d.hi[k] = v[k + 3];
    if (d.lo[k] > d.hi[k])
      throw Error(fmt::format("domain '{}': {} > {}", text, kNames[k], kNames[k + 3]));
  }
  return d;
}

std::string domain_bounds_string(const Domain& domain) {
  std::string s;
  for (int k = 0; k < 6; ++k) {
    if (k > 0) s.push_back(',');
    detail::append_double(s, k < 3 ? domain.lo[k] : domain.hi[k - 3]);
  }
  return s;
}

std::array<bool, 3> parse_axes(std::string_view text) {
  std::array<bool, 3> axes{false, false, false};
  if (text.empty()) throw Error("periodic axes must be a non-empty subset of 'xyz' (e.g. 'xy')");
  for (const char c : text) {
    const int k = c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
    if (k < 0) throw Error(fmt::format("periodic axes '{}': '{}' is not one of x, y, z", text, c));
    if (axes[k]) throw Error(fmt::format("periodic axes '{}': '{}' is given twice", text, c));
    axes[k] = true;
  }
  return axes;
}

std::string axes_string(const std::array<bool, 3>& axes) {
  std::string s;
  for (int k = 0; k < 3; ++k)
    if (axes[k]) s.push_back("xyz"[k]);
  return s;
}

}  // namespace mgcd::io
