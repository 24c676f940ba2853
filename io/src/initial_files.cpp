#include "mgcd/io/initial_files.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "csv_rows.hpp"
#include "file_read.hpp"
#include "mgcd/io/error.hpp"

namespace mgcd::io {

namespace {

using detail::throw_at;
using dem::Vec3d;

constexpr std::string_view kCsvHeader7 = "x,y,z,r,vx,vy,vz";
constexpr std::string_view kCsvHeader4 = "x,y,z,r";

std::string_view first_line(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::string_view s = text.substr(0, text.find('\n'));
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

// ---- LAMMPS data files -------------------------------------------------------------------

// One line of a data file: its number, and its words with the comment (from '#') removed.
struct Words {
  std::size_t line = 0;
  std::vector<std::string_view> w;
  std::string_view comment;  // after '#', trimmed
};

class Lines {
 public:
  Lines(std::string_view text, std::string_view source) : text_(text), source_(source) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  }
  /// The next line (blank lines included: w empty); false at the end.
  bool next(Words& out) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    std::string_view s = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    out.line = line_;
    out.w.clear();
    out.comment = {};
    if (const std::size_t hash = s.find('#'); hash != std::string_view::npos) {
      out.comment = s.substr(hash + 1);
      const std::size_t b = out.comment.find_first_not_of(" \t");
      out.comment = b == std::string_view::npos ? std::string_view{} : out.comment.substr(b);
      while (!out.comment.empty() && (out.comment.back() == ' ' || out.comment.back() == '\t'))
        out.comment.remove_suffix(1);
      s = s.substr(0, hash);
    }
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
      const std::size_t b = i;
      while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
      if (i > b) out.w.push_back(s.substr(b, i - b));
    }
    return true;
  }
  [[nodiscard]] std::string_view source() const noexcept { return source_; }

 private:
  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

double to_double(std::string_view s, std::string_view source, std::size_t line,
                 std::string_view name) {
  return detail::parse_double_field(s, source, line, name);
}

std::uint64_t to_uint(std::string_view s, std::string_view source, std::size_t line,
                      std::string_view name) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size())
    throw_at(source, line, fmt::format("{} '{}' is not a non-negative integer", name, s));
  return v;
}

std::int64_t to_int(std::string_view s, std::string_view source, std::size_t line,
                    std::string_view name) {
  std::int64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size())
    throw_at(source, line, fmt::format("{} '{}' is not an integer", name, s));
  return v;
}

bool is_section(std::string_view w) {
  for (std::string_view s : {"Atoms", "Velocities", "Masses", "Bonds", "Angles", "Dihedrals",
                             "Impropers", "Ellipsoids", "Lines", "Triangles", "Bodies",
                             "Pair Coeffs", "PairIJ Coeffs"})
    if (w == s) return true;
  return false;
}

}  // namespace

dem::InitialState parse_initial_csv(std::string_view text, std::string_view source) {
  dem::InitialState s;
  const std::string_view header = first_line(text);
  const bool with_velocity = header != kCsvHeader4;
  auto position_row = [&](std::size_t line, const auto& f) {
    s.position.emplace_back(to_double(f[0], source, line, "x"), to_double(f[1], source, line, "y"),
                            to_double(f[2], source, line, "z"));
    const double r = to_double(f[3], source, line, "r");
    if (!(std::isfinite(r) && r > 0.0))
      throw_at(source, line, fmt::format("field 'r': radius {} must be finite and > 0 (m)", r));
    s.radius.push_back(r);
    const Vec3d& x = s.position.back();
    if (!(std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z())))
      throw_at(source, line, "position is not finite");
  };
  if (with_velocity) {
    detail::for_each_csv_row<7>(text, source, kCsvHeader7,
                                [&](std::size_t line, std::size_t, const auto& f) {
                                  position_row(line, f);
                                  const Vec3d v(to_double(f[4], source, line, "vx"),
                                                to_double(f[5], source, line, "vy"),
                                                to_double(f[6], source, line, "vz"));
                                  if (!(std::isfinite(v.x()) && std::isfinite(v.y()) &&
                                        std::isfinite(v.z())))
                                    throw_at(source, line, "velocity is not finite");
                                  s.velocity.push_back(v);
                                });
  } else {
    detail::for_each_csv_row<4>(text, source, kCsvHeader4,
                                [&](std::size_t line, std::size_t, const auto& f) {
                                  position_row(line, f);
                                });
  }
  if (s.position.empty()) throw_at(source, 2, "no particles (the file has only the header)");
  return s;
}

dem::InitialState read_initial_csv(const std::filesystem::path& path) {
  const std::string text = detail::read_all(path);
  return parse_initial_csv(text, path.string());
}

LammpsData parse_lammps_data(std::string_view text, std::string_view source) {
  Lines lines(text, source);
  Words w;
  if (!lines.next(w)) throw_at(source, 1, "empty file (expected a LAMMPS data file)");
  // Line 1 is the title. Then the header, up to the first section keyword.
  std::uint64_t atoms = 0;
  bool have_atoms = false;
  std::uint64_t types = 0;
  double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.0, 0.0, 0.0};
  bool have_bounds[3] = {false, false, false};
  bool more = lines.next(w);
  auto section_name = [](const Words& x) {
    if (x.w.size() >= 2 && (x.w[1] == "Coeffs")) return std::string(x.w[0]) + " Coeffs";
    return x.w.empty() ? std::string() : std::string(x.w[0]);
  };
  for (; more; more = lines.next(w)) {
    if (w.w.empty()) continue;
    if (is_section(section_name(w))) break;
    const auto& v = w.w;
    if (v.size() == 2 && v[1] == "atoms") {
      atoms = to_uint(v[0], source, w.line, "atom count");
      have_atoms = true;
    } else if (v.size() == 3 && v[1] == "atom" && v[2] == "types") {
      types = to_uint(v[0], source, w.line, "atom type count");
    } else if (v.size() == 4 && v[3].size() == 3 && v[2].size() == 3 &&
               v[2].substr(1) == "lo" && v[3].substr(1) == "hi" && v[2][0] == v[3][0] &&
               (v[2][0] == 'x' || v[2][0] == 'y' || v[2][0] == 'z')) {
      const int axis = v[2][0] - 'x';
      lo[axis] = to_double(v[0], source, w.line, v[2]);
      hi[axis] = to_double(v[1], source, w.line, v[3]);
      if (!(std::isfinite(lo[axis]) && std::isfinite(hi[axis]) && hi[axis] > lo[axis]))
        throw_at(source, w.line, fmt::format("{} {} must be finite with {} > {}", v[2], v[3],
                                             v[3], v[2]));
      have_bounds[axis] = true;
    } else if (v.size() >= 3 && v[v.size() - 1] == "yz" && v[v.size() - 2] == "xz") {
      throw_at(source, w.line, "triclinic boxes (xy xz yz) are not supported");
    } else if (v.size() == 2 || v.size() == 3) {
      // Other counts (bonds, angles, ...): only zero is meaningful for granular spheres.
      if (to_uint(v[0], source, w.line, "count") != 0)
        throw_at(source, w.line,
                 fmt::format("'{}' is not supported (spheres only: atoms and atom types)",
                             v.size() == 2 ? std::string(v[1])
                                           : fmt::format("{} {}", v[1], v[2])));
    } else {
      throw_at(source, w.line, fmt::format("unrecognised header line (first word '{}')", v[0]));
    }
  }
  if (!have_atoms) throw_at(source, w.line, "the header has no 'N atoms' line");
  for (int a = 0; a < 3; ++a)
    if (!have_bounds[a])
      throw_at(source, w.line, fmt::format("the header has no '{0}lo {0}hi' line",
                                           static_cast<char>('x' + a)));
  if (atoms == 0) throw_at(source, w.line, "the file has 0 atoms");
  if (atoms > 0xFFFFFFFEull) throw_at(source, w.line, "more than 2^32 - 2 atoms");
  if (hi[2] <= 0.0) throw_at(source, w.line, "zhi must be > 0 (the bottom wall is at z = 0)");

  LammpsData d;
  dem::InitialState& s = d.state;
  d.atom_types = types;
  s.box = dem::PackingBox{hi[0] - lo[0], hi[1] - lo[1], hi[2]};
  const std::size_t n = static_cast<std::size_t>(atoms);
  std::unordered_map<std::uint64_t, std::size_t> slot;
  bool have_atoms_section = false, have_velocities = false;
  std::size_t atoms_line = 0;

  while (more) {
    if (w.w.empty()) {
      more = lines.next(w);
      continue;
    }
    const std::string name = section_name(w);
    if (name != "Atoms" && name != "Velocities")
      throw_at(source, w.line,
               fmt::format("section '{}' is not supported (only Atoms and Velocities)", name));
    if (w.w.size() != 1)
      throw_at(source, w.line, fmt::format("unexpected text after the section name '{}'", name));
    const bool is_atoms = name == "Atoms";
    if ((is_atoms && have_atoms_section) || (!is_atoms && have_velocities))
      throw_at(source, w.line, fmt::format("second '{}' section", name));
    if (is_atoms) {
      if (!w.comment.empty() && w.comment != "sphere" && w.comment != "granular")
        throw_at(source, w.line,
                 fmt::format("atom style '{}' is not supported (sphere: id type diameter "
                             "density x y z)",
                             w.comment));
      have_atoms_section = true;
      atoms_line = w.line;
      s.position.reserve(n);
      s.radius.reserve(n);
      s.species.reserve(n);
      s.id.reserve(n);
      d.density.reserve(n);
    } else {
      if (!have_atoms_section)
        throw_at(source, w.line, "the Velocities section must follow the Atoms section");
      have_velocities = true;
      s.velocity.assign(n, Vec3d::Zero());
      s.omega.assign(n, Vec3d::Zero());
    }
    const std::size_t header_line = w.line;
    std::size_t rows = 0;
    std::vector<bool> seen(is_atoms ? 0 : n, false);
    while (rows < n) {
      if (!lines.next(w))
        throw_at(source, w.line + 1,
                 fmt::format("the {} section (line {}) ends after {} of {} rows", name,
                             header_line, rows, n));
      if (w.w.empty()) continue;
      if (is_section(section_name(w)))
        throw_at(source, w.line,
                 fmt::format("the {} section (line {}) has {} rows, the header says {} atoms",
                             name, header_line, rows, n));
      const auto& v = w.w;
      if (is_atoms) {
        if (v.size() != 7 && v.size() != 10)
          throw_at(source, w.line,
                   fmt::format("expected 7 or 10 columns (id type diameter density x y z [ix iy "
                               "iz]), found {}",
                               v.size()));
        const std::uint64_t id = to_uint(v[0], source, w.line, "atom id");
        const std::uint64_t type = to_uint(v[1], source, w.line, "atom type");
        if (type < 1 || (types > 0 && type > types))
          throw_at(source, w.line,
                   fmt::format("atom type {} is outside 1..{} (the header's atom types)", type,
                               types));
        const double diameter = to_double(v[2], source, w.line, "diameter");
        const double density = to_double(v[3], source, w.line, "density");
        if (!(std::isfinite(diameter) && diameter > 0.0))
          throw_at(source, w.line, fmt::format("diameter {} must be finite and > 0 (m)", diameter));
        if (!(std::isfinite(density) && density > 0.0))
          throw_at(source, w.line,
                   fmt::format("density {} must be finite and > 0 (kg/m^3)", density));
        double x[3];
        for (int a = 0; a < 3; ++a) {
          x[a] = to_double(v[4 + static_cast<std::size_t>(a)], source, w.line,
                           std::string_view("xyz" + a, 1));
          if (!std::isfinite(x[a])) throw_at(source, w.line, "position is not finite");
        }
        if (v.size() == 10) {
          const double len[3] = {hi[0] - lo[0], hi[1] - lo[1], 0.0};
          for (int a = 0; a < 3; ++a) {
            const std::int64_t image =
                to_int(v[7 + static_cast<std::size_t>(a)], source, w.line, "image flag");
            if (a == 2 && image != 0)
              throw_at(source, w.line, "image flag iz must be 0 (z is not periodic)");
            x[a] += static_cast<double>(image) * len[a];
          }
        }
        if (!slot.emplace(id, s.position.size()).second)
          throw_at(source, w.line, fmt::format("atom id {} appears twice", id));
        s.position.emplace_back(x[0] - lo[0], x[1] - lo[1], x[2]);
        s.radius.push_back(0.5 * diameter);
        s.species.push_back(static_cast<std::uint32_t>(type - 1));
        s.id.push_back(id);
        d.density.push_back(density);
      } else {
        if (v.size() != 7)
          throw_at(source, w.line,
                   fmt::format("expected 7 columns (id vx vy vz wx wy wz), found {}", v.size()));
        const std::uint64_t id = to_uint(v[0], source, w.line, "atom id");
        const auto it = slot.find(id);
        if (it == slot.end())
          throw_at(source, w.line, fmt::format("atom id {} is not in the Atoms section", id));
        if (seen[it->second])
          throw_at(source, w.line, fmt::format("atom id {} appears twice", id));
        seen[it->second] = true;
        double c[6];
        for (std::size_t k = 0; k < 6; ++k) {
          c[k] = to_double(v[1 + k], source, w.line, "velocity");
          if (!std::isfinite(c[k])) throw_at(source, w.line, "velocity is not finite");
        }
        s.velocity[it->second] = Vec3d(c[0], c[1], c[2]);
        s.omega[it->second] = Vec3d(c[3], c[4], c[5]);
      }
      ++rows;
    }
    more = lines.next(w);
  }
  if (!have_atoms_section) throw_at(source, atoms_line == 0 ? w.line : atoms_line, "no Atoms section");
  return d;
}

LammpsData read_lammps_data(const std::filesystem::path& path) {
  const std::string text = detail::read_all(path);
  return parse_lammps_data(text, path.string());
}

}  // namespace mgcd::io
