#include "scenario_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mgcd/io/error.hpp"

namespace mgcd::io::detail {

namespace {

std::string_view type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string unit_suffix(std::string_view unit) {
  return unit.empty() ? std::string() : fmt::format(" ({})", unit);
}

}  // namespace

void scenario_error(std::string_view source, const toml::source_region& where,
                    const std::string& what) {
  if (where.begin.line == 0) throw Error(fmt::format("'{}': {}", source, what));
  throw Error(fmt::format("'{}' line {}, column {}: {}", source, where.begin.line,
                          where.begin.column, what));
}

bool Range::contains(double v) const noexcept {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::describe() const {
  const bool has_lo = lo > -1.0e308;
  const bool has_hi = hi < 1.0e308;
  if (has_lo && has_hi)
    return fmt::format("must be in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  if (has_lo) return fmt::format("must be {} {}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("must be {} {}", hi_open ? "<" : "<=", hi);
  return "must be finite";
}

Section::Section(std::string_view source, const toml::table* table, std::string path,
                 toml::source_region where)
    : source_(source), table_(table), path_(std::move(path)),
      where_(table != nullptr && table->source().begin.line != 0 ? table->source() : where) {}

std::string Section::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

std::size_t Section::line() const noexcept { return where_.begin.line; }

void Section::allow(std::initializer_list<std::string_view> known) const {
  if (table_ == nullptr) return;
  const toml::key* first = nullptr;
  for (auto&& [k, v] : *table_) {
    (void)v;
    if (std::find(known.begin(), known.end(), k.str()) != known.end()) continue;
    if (first == nullptr || k.source().begin < first->source().begin) first = &k;
  }
  if (first == nullptr) return;
  std::string list;
  for (std::string_view s : known) list += (list.empty() ? "" : ", ") + std::string(s);
  scenario_error(source_, first->source(),
                 fmt::format("{}: unknown key (known {}: {})", key_path(first->str()),
                             path_.empty() ? "at the top level" : "in " + path_, list));
}

const toml::node* Section::find(std::string_view key) const {
  return table_ == nullptr ? nullptr : table_->get(key);
}

bool Section::has(std::string_view key) const { return find(key) != nullptr; }

void Section::fail(std::string_view key, const std::string& what) const {
  const toml::node* n = find(key);
  scenario_error(source_, n != nullptr ? n->source() : where_,
                 fmt::format("{}: {}", key_path(key), what));
}

void Section::fail_here(const std::string& what) const {
  scenario_error(source_, where_,
                 path_.empty() ? what : fmt::format("{}: {}", path_, what));
}

void Section::wrong_type(std::string_view key, const toml::node& n,
                         std::string_view expected) const {
  scenario_error(source_, n.source(),
                 fmt::format("{}: expected {}, found {}", key_path(key), expected,
                             type_name(n.type())));
}

std::optional<double> Section::number(std::string_view key, std::string_view unit,
                                      const Range& range) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  double v = 0.0;
  if (const auto* f = n->as_floating_point())
    v = f->get();
  else if (const auto* i = n->as_integer())
    v = static_cast<double>(i->get());
  else
    wrong_type(key, *n, fmt::format("a number{}", unit_suffix(unit)));
  if (!std::isfinite(v) || !range.contains(v)) {
    // Past the implicit bound of every range (1e308 in magnitude) "must be > 0" alone would
    // name a condition the value meets.
    const bool beyond = std::isfinite(v) && std::fabs(v) > 1.0e308;
    scenario_error(source_, n->source(),
                   fmt::format("{} = {}: {}{}{}", key_path(key), v, range.describe(),
                               beyond ? " and at most 1e308 in magnitude" : "",
                               unit_suffix(unit)));
  }
  return v;
}

double Section::number_or(std::string_view key, double def, std::string_view unit,
                          const Range& range) const {
  return number(key, unit, range).value_or(def);
}

std::optional<std::uint64_t> Section::integer(std::string_view key, std::string_view unit,
                                              std::uint64_t lo, std::uint64_t hi) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  const auto* i = n->as_integer();
  if (i == nullptr) {
    if (const auto* f = n->as_floating_point(); f != nullptr)
      scenario_error(source_, n->source(),
                     fmt::format("{}: expected an integer{}, found the float {} (write e.g. "
                                 "300000 or 300_000, not 3e5)",
                                 key_path(key), unit_suffix(unit), f->get()));
    wrong_type(key, *n, fmt::format("an integer{}", unit_suffix(unit)));
  }
  const std::int64_t v = i->get();
  if (v < 0 || static_cast<std::uint64_t>(v) < lo || static_cast<std::uint64_t>(v) > hi) {
    const std::string bound =
        hi == std::numeric_limits<std::uint64_t>::max() ? fmt::format("must be >= {}", lo)
                                                         : fmt::format("must be in [{}, {}]", lo, hi);
    scenario_error(source_, n->source(),
                   fmt::format("{} = {}: {}{}", key_path(key), v, bound, unit_suffix(unit)));
  }
  return static_cast<std::uint64_t>(v);
}

std::uint64_t Section::integer_or(std::string_view key, std::uint64_t def, std::string_view unit,
                                  std::uint64_t lo, std::uint64_t hi) const {
  return integer(key, unit, lo, hi).value_or(def);
}

std::optional<bool> Section::boolean(std::string_view key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  const auto* b = n->as_boolean();
  if (b == nullptr) wrong_type(key, *n, "a boolean (true or false)");
  return b->get();
}

std::optional<std::string> Section::string(std::string_view key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) wrong_type(key, *n, "a string");
  return s->get();
}

std::optional<std::string> Section::choice(std::string_view key,
                                           std::initializer_list<std::string_view> choices) const {
  std::optional<std::string> s = string(key);
  if (!s) return s;
  if (std::find(choices.begin(), choices.end(), *s) != choices.end()) return s;
  std::string list;
  for (std::string_view c : choices) list += (list.empty() ? "\"" : ", \"") + std::string(c) + "\"";
  fail(key, fmt::format("\"{}\" is not one of {}", *s, list));
}

std::optional<std::vector<std::string>> Section::strings(std::string_view key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  const auto* a = n->as_array();
  if (a == nullptr) wrong_type(key, *n, "an array of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    const auto* s = e.as_string();
    if (s == nullptr)
      scenario_error(source_, e.source(),
                     fmt::format("{}: expected an array of strings, found {} in it", key_path(key),
                                 type_name(e.type())));
    out.push_back(s->get());
  }
  return out;
}

const toml::table* Section::table(std::string_view key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return nullptr;
  const auto* t = n->as_table();
  if (t == nullptr) wrong_type(key, *n, fmt::format("a table ([{}])", key_path(key)));
  return t;
}

const toml::array* Section::table_array(std::string_view key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return nullptr;
  const auto* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    wrong_type(key, *n, fmt::format("an array of tables ([[{}]])", key_path(key)));
  return a;
}

}  // namespace mgcd::io::detail
