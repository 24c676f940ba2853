#pragma once
// Internal: reading one TOML table of a scenario key by key, with the checks every key gets
// (known key, type, range) and messages that name the file, the line and the key:
//   'bed.toml' line 7, column 1: material.k_m: unknown key (known: k_n, k_s, ...)
// Keys are looked up through a Section, which remembers which keys the parser knows, so that a
// typo is reported before any value is used.

#include <toml++/toml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mgcd::io::detail {

/// Throws Error "'source' line L, column C: what" (or "'source': what" without a position).
[[noreturn]] void scenario_error(std::string_view source, const toml::source_region& where,
                                 const std::string& what);

/// A closed or open interval for range checks, printed in messages ("must be > 0").
struct Range {
  double lo = -1.0e308;
  double hi = 1.0e308;
  bool lo_open = false;
  bool hi_open = false;
  static Range positive() { return Range{0.0, 1.0e308, true, false}; }
  static Range non_negative() { return Range{0.0, 1.0e308, false, false}; }
  static Range between(double a, double b, bool a_open = false, bool b_open = false) {
    return Range{a, b, a_open, b_open};
  }
  [[nodiscard]] bool contains(double v) const noexcept;
  [[nodiscard]] std::string describe() const;
};

class Section {
 public:
  /// `table` may be null (the section is absent: every key takes its default). `path` is the
  /// key prefix in messages ("material", "species[1]"); "" for the top level.
  Section(std::string_view source, const toml::table* table, std::string path,
          toml::source_region where = {});

  /// Throws on the first key (in document order) that is not in `known`.
  void allow(std::initializer_list<std::string_view> known) const;

  [[nodiscard]] bool has(std::string_view key) const;
  /// Numbers: TOML floats or integers. Non-finite values and values outside `range` are errors.
  [[nodiscard]] std::optional<double> number(std::string_view key, std::string_view unit,
                                             const Range& range) const;
  [[nodiscard]] double number_or(std::string_view key, double def, std::string_view unit,
                                 const Range& range) const;
  /// Integers in [lo, hi] (TOML integers only; a float such as 3e5 is a type error).
  [[nodiscard]] std::optional<std::uint64_t> integer(std::string_view key, std::string_view unit,
                                                     std::uint64_t lo, std::uint64_t hi) const;
  [[nodiscard]] std::uint64_t integer_or(std::string_view key, std::uint64_t def,
                                         std::string_view unit, std::uint64_t lo,
                                         std::uint64_t hi) const;
  [[nodiscard]] std::optional<bool> boolean(std::string_view key) const;
  [[nodiscard]] std::optional<std::string> string(std::string_view key) const;
  /// One of `choices`.
  [[nodiscard]] std::optional<std::string> choice(std::string_view key,
                                                  std::initializer_list<std::string_view> choices) const;
  [[nodiscard]] std::optional<std::vector<std::string>> strings(std::string_view key) const;
  /// A sub-table (null when absent); a value of another type is an error.
  [[nodiscard]] const toml::table* table(std::string_view key) const;
  /// An array of tables (null when absent).
  [[nodiscard]] const toml::array* table_array(std::string_view key) const;

  /// Throws at the key's line (or the table's when the key is absent).
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  /// Throws at the table's header line.
  [[noreturn]] void fail_here(const std::string& what) const;

  [[nodiscard]] std::string key_path(std::string_view key) const;
  [[nodiscard]] std::size_t line() const noexcept;
  [[nodiscard]] std::string_view source() const noexcept { return source_; }

 private:
  [[nodiscard]] const toml::node* find(std::string_view key) const;
  [[noreturn]] void wrong_type(std::string_view key, const toml::node& n,
                               std::string_view expected) const;

  std::string_view source_;
  const toml::table* table_;
  std::string path_;
  toml::source_region where_;
};

}  // namespace mgcd::io::detail
