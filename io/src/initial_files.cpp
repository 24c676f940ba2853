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

using dem::Vec3d;
using detail::throw_at;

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
  for (std::string_view s :
       {"Atoms", "Velocities", "Masses", "Bonds", "Angles", "Dihedrals", "Impropers", "Ellipsoids",
        "Lines", "Triangles", "Bodies", "Pair Coeffs", "PairIJ Coeffs"})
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
    detail::for_each_csv_row<7>(
        text, source, kCsvHeader7, [&](std::size_t line, std::size_t, const auto& f) {
          position_row(line, f);
          const Vec3d v(to_double(f[4], source, line, "vx"), to_double(f[5], source, line, "vy"),
                        to_double(f[6], source, line, "vz"));
          if (!(std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z())))
            throw_at(source, line, "velocity is not finite");
          s.velocity.push_back(v);
        });
  } else {
    detail::for_each_csv_row<4>(
        text, source, kCsvHeader4,
        [&](std::size_t line, std::size_t, const auto& f) { position_row(line, f); });
  }
  if (s.position.empty()) throw_at(source, 2, "no particles (the file has only the header)");
  return s;
}

dem::InitialState read_initial_csv(const std::filesystem::path& path) {
  const std::string text = detail::read_all(path);
  return parse_initial_csv(text, path.string());
}

namespace {

std::string section_name(const Words& x) {
  if (x.w.size() >= 2 && (x.w[1] == "Coeffs")) return std::string(x.w[0]) + " Coeffs";
  return x.w.empty() ? std::string() : std::string(x.w[0]);
}

// A data file read in three steps: the header (counts and bounds, up to the first section
// keyword), then each section's start line, then its rows.
class LammpsReader {
 public:
  LammpsReader(std::string_view text, std::string_view source)
      : lines_(text, source), source_(source), bytes_(text.size()) {}

  LammpsData read() {
    if (!lines_.next(w_)) throw_at(source_, 1, "empty file (expected a LAMMPS data file)");
    header();  // line 1 is the title
    d_.atom_types = types_;
    d_.state.box = dem::PackingBox{hi_[0] - lo_[0], hi_[1] - lo_[1], hi_[2]};
    while (more_) {
      if (w_.w.empty()) {
        more_ = lines_.next(w_);
        continue;
      }
      section();
      more_ = lines_.next(w_);
    }
    if (!have_atoms_section_)
      throw_at(source_, atoms_line_ == 0 ? w_.line : atoms_line_, "no Atoms section");
    return std::move(d_);
  }

 private:
  void header() {
    bool have_atoms = false;
    std::size_t atoms_count_line = 0;
    bool have_bounds[3] = {false, false, false};
    for (more_ = lines_.next(w_); more_; more_ = lines_.next(w_)) {
      if (w_.w.empty()) continue;
      if (is_section(section_name(w_))) break;
      const auto& v = w_.w;
      if (v.size() == 2 && v[1] == "atoms") {
        atoms_ = to_uint(v[0], source_, w_.line, "atom count");
        atoms_count_line = w_.line;
        have_atoms = true;
      } else if (v.size() == 3 && v[1] == "atom" && v[2] == "types") {
        types_ = to_uint(v[0], source_, w_.line, "atom type count");
      } else if (v.size() == 4 && v[3].size() == 3 && v[2].size() == 3 && v[2].substr(1) == "lo" &&
                 v[3].substr(1) == "hi" && v[2][0] == v[3][0] &&
                 (v[2][0] == 'x' || v[2][0] == 'y' || v[2][0] == 'z')) {
        const int axis = v[2][0] - 'x';
        lo_[axis] = to_double(v[0], source_, w_.line, v[2]);
        hi_[axis] = to_double(v[1], source_, w_.line, v[3]);
        if (!(std::isfinite(lo_[axis]) && std::isfinite(hi_[axis]) && hi_[axis] > lo_[axis]))
          throw_at(source_, w_.line,
                   fmt::format("{} {} must be finite with {} > {}", v[2], v[3], v[3], v[2]));
        have_bounds[axis] = true;
      } else if (v.size() >= 3 && v[v.size() - 1] == "yz" && v[v.size() - 2] == "xz") {
        throw_at(source_, w_.line, "triclinic boxes (xy xz yz) are not supported");
      } else if (v.size() == 2 || v.size() == 3) {
        // Other counts (bonds, angles, ...): only zero is meaningful for granular spheres.
        if (to_uint(v[0], source_, w_.line, "count") != 0)
          throw_at(
              source_, w_.line,
              fmt::format("'{}' is not supported (spheres only: atoms and atom types)",
                          v.size() == 2 ? std::string(v[1]) : fmt::format("{} {}", v[1], v[2])));
      } else {
        throw_at(source_, w_.line, fmt::format("unrecognised header line (first word '{}')", v[0]));
      }
    }
    if (!have_atoms) throw_at(source_, w_.line, "the header has no 'N atoms' line");
    for (int a = 0; a < 3; ++a)
      if (!have_bounds[a])
        throw_at(source_, w_.line,
                 fmt::format("the header has no '{0}lo {0}hi' line", static_cast<char>('x' + a)));
    if (atoms_ == 0) throw_at(source_, w_.line, "the file has 0 atoms");
    if (atoms_ > 0xFFFFFFFEull) throw_at(source_, w_.line, "more than 2^32 - 2 atoms");
    // Every Atoms row takes at least 14 bytes ("1 1 1 1 1 1 1\n"): a count the file cannot hold
    // is refused before anything is reserved for it.
    if (atoms_ > (bytes_ + 1) / 14)
      throw_at(source_, atoms_count_line,
               fmt::format("the header says {} atoms, but the file's {} bytes hold at most {} "
                           "Atoms rows",
                           atoms_, bytes_, (bytes_ + 1) / 14));
    if (hi_[2] <= 0.0) throw_at(source_, w_.line, "zhi must be > 0 (the bottom wall is at z = 0)");
  }

  // The section that starts at w_ (its name line), then its rows.
  void section() {
    const std::string name = section_name(w_);
    if (name != "Atoms" && name != "Velocities")
      throw_at(source_, w_.line,
               fmt::format("section '{}' is not supported (only Atoms and Velocities)", name));
    if (w_.w.size() != 1)
      throw_at(source_, w_.line, fmt::format("unexpected text after the section name '{}'", name));
    const bool is_atoms = name == "Atoms";
    if ((is_atoms && have_atoms_section_) || (!is_atoms && have_velocities_))
      throw_at(source_, w_.line, fmt::format("second '{}' section", name));
    const std::size_t n = static_cast<std::size_t>(atoms_);
    dem::InitialState& s = d_.state;
    if (is_atoms) {
      if (!w_.comment.empty() && w_.comment != "sphere" && w_.comment != "granular")
        throw_at(source_, w_.line,
                 fmt::format("atom style '{}' is not supported (sphere: id type diameter "
                             "density x y z)",
                             w_.comment));
      have_atoms_section_ = true;
      atoms_line_ = w_.line;
      s.position.reserve(n);
      s.radius.reserve(n);
      s.species.reserve(n);
      s.id.reserve(n);
      d_.density.reserve(n);
    } else {
      if (!have_atoms_section_)
        throw_at(source_, w_.line, "the Velocities section must follow the Atoms section");
      have_velocities_ = true;
      s.velocity.assign(n, Vec3d::Zero());
      s.omega.assign(n, Vec3d::Zero());
      seen_.assign(n, false);
    }
    const std::size_t header_line = w_.line;
    for (std::size_t rows = 0; rows < n;) {
      if (!lines_.next(w_))
        throw_at(source_, w_.line + 1,
                 fmt::format("the {} section (line {}) ends after {} of {} rows", name, header_line,
                             rows, n));
      if (w_.w.empty()) continue;
      if (is_section(section_name(w_)))
        throw_at(source_, w_.line,
                 fmt::format("the {} section (line {}) has {} rows, the header says {} atoms", name,
                             header_line, rows, n));
      if (is_atoms)
        atom_row();
      else
        velocity_row();
      ++rows;
    }
  }

  // id type diameter density x y z [ix iy iz]
  void atom_row() {
    const auto& v = w_.w;
    if (v.size() != 7 && v.size() != 10)
      throw_at(source_, w_.line,
               fmt::format("expected 7 or 10 columns (id type diameter density x y z [ix iy "
                           "iz]), found {}",
                           v.size()));
    const std::uint64_t id = to_uint(v[0], source_, w_.line, "atom id");
    const std::uint64_t type = to_uint(v[1], source_, w_.line, "atom type");
    if (type < 1 || (types_ > 0 && type > types_))
      throw_at(
          source_, w_.line,
          fmt::format("atom type {} is outside 1..{} (the header's atom types)", type, types_));
    const double diameter = to_double(v[2], source_, w_.line, "diameter");
    const double density = to_double(v[3], source_, w_.line, "density");
    if (!(std::isfinite(diameter) && diameter > 0.0))
      throw_at(source_, w_.line, fmt::format("diameter {} must be finite and > 0 (m)", diameter));
    if (!(std::isfinite(density) && density > 0.0))
      throw_at(source_, w_.line,
               fmt::format("density {} must be finite and > 0 (kg/m^3)", density));
    double x[3];
    for (int a = 0; a < 3; ++a) {
      x[a] = to_double(v[4 + static_cast<std::size_t>(a)], source_, w_.line,
                       std::string_view("xyz").substr(static_cast<std::size_t>(a), 1));
      if (!std::isfinite(x[a])) throw_at(source_, w_.line, "position is not finite");
    }
    if (v.size() == 10) {
      const double len[3] = {hi_[0] - lo_[0], hi_[1] - lo_[1], 0.0};
      for (int a = 0; a < 3; ++a) {
        const std::int64_t image =
            to_int(v[7 + static_cast<std::size_t>(a)], source_, w_.line, "image flag");
        if (a == 2 && image != 0)
          throw_at(source_, w_.line, "image flag iz must be 0 (z is not periodic)");
        x[a] += static_cast<double>(image) * len[a];
      }
    }
    dem::InitialState& s = d_.state;
    if (!slot_.emplace(id, s.position.size()).second)
      throw_at(source_, w_.line, fmt::format("atom id {} appears twice", id));
    s.position.emplace_back(x[0] - lo_[0], x[1] - lo_[1], x[2]);
    s.radius.push_back(0.5 * diameter);
    s.species.push_back(static_cast<std::uint32_t>(type - 1));
    s.id.push_back(id);
    d_.density.push_back(density);
  }

  // id vx vy vz wx wy wz
  void velocity_row() {
    const auto& v = w_.w;
    if (v.size() != 7)
      throw_at(source_, w_.line,
               fmt::format("expected 7 columns (id vx vy vz wx wy wz), found {}", v.size()));
    const std::uint64_t id = to_uint(v[0], source_, w_.line, "atom id");
    const auto it = slot_.find(id);
    if (it == slot_.end())
      throw_at(source_, w_.line, fmt::format("atom id {} is not in the Atoms section", id));
    if (seen_[it->second]) throw_at(source_, w_.line, fmt::format("atom id {} appears twice", id));
    seen_[it->second] = true;
    double c[6];
    for (std::size_t k = 0; k < 6; ++k) {
      c[k] = to_double(v[1 + k], source_, w_.line, "velocity");
      if (!std::isfinite(c[k])) throw_at(source_, w_.line, "velocity is not finite");
    }
    d_.state.velocity[it->second] = Vec3d(c[0], c[1], c[2]);
    d_.state.omega[it->second] = Vec3d(c[3], c[4], c[5]);
  }

  Lines lines_;
  std::string_view source_;
  std::size_t bytes_;  // the file's size: bounds what a header count may announce
  Words w_;
  bool more_ = false;
  std::uint64_t atoms_ = 0, types_ = 0;
  double lo_[3] = {0.0, 0.0, 0.0}, hi_[3] = {0.0, 0.0, 0.0};
  LammpsData d_;
  std::unordered_map<std::uint64_t, std::size_t> slot_;
  std::vector<bool> seen_;  // Velocities: the atoms given a row
  bool have_atoms_section_ = false, have_velocities_ = false;
  std::size_t atoms_line_ = 0;
};

}  // namespace

LammpsData parse_lammps_data(std::string_view text, std::string_view source) {
  return LammpsReader(text, source).read();
}

LammpsData read_lammps_data(const std::filesystem::path& path) {
  const std::string text = detail::read_all(path);
  return parse_lammps_data(text, path.string());
}

}  // namespace mgcd::io
