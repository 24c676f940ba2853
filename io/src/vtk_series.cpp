#include "mgcd/io/vtk_series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>
#include <utility>

#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/error.hpp"
#include "vtk_frame.hpp"

namespace mgcd::io {
namespace fs = std::filesystem;

namespace {

constexpr const char* kSeries = "series.pvd";
constexpr const char* kContacts = "contacts.pvd";

void make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(fmt::format("cannot create the folder '{}': {}", dir.string(),
                            ec ? ec.message() : "not a directory"));
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string xml_unescape(std::string_view s) {
  static constexpr std::pair<std::string_view, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t k = 0; k < s.size();) {
    bool matched = false;
    if (s[k] == '&')
      for (const auto& [name, c] : kEntities)
        if (s.substr(k, name.size()) == name) {
          out += c;
          k += name.size();
          matched = true;
          break;
        }
    if (!matched) out += s[k++];
  }
  return out;
}

// The value of attribute `name` inside one element's text `elem` ("<DataSet a="1" b='2'/>").
bool attribute(std::string_view elem, std::string_view name, std::string& value) {
  for (std::size_t at = elem.find(name); at != std::string_view::npos;
       at = elem.find(name, at + 1)) {
    const bool starts = at > 0 && (elem[at - 1] == ' ' || elem[at - 1] == '\t' ||
                                   elem[at - 1] == '\n' || elem[at - 1] == '\r');
    std::size_t k = at + name.size();
    while (k < elem.size() && (elem[k] == ' ' || elem[k] == '\t')) ++k;
    if (!starts || k >= elem.size() || elem[k] != '=') continue;
    ++k;
    while (k < elem.size() && (elem[k] == ' ' || elem[k] == '\t')) ++k;
    if (k >= elem.size() || (elem[k] != '"' && elem[k] != '\'')) return false;
    const char quote = elem[k];
    const std::size_t end = elem.find(quote, k + 1);
    if (end == std::string_view::npos) return false;
    value = xml_unescape(elem.substr(k + 1, end - k - 1));
    return true;
  }
  return false;
}

std::string frame_name(const char* folder, const char* stem, std::size_t index,
                       const char* ext = "vtu") {
  return fmt::format("{}/{}_{:06d}.{}", folder, stem, index, ext);
}

// A rank's piece of a frame, relative to the frame's folder.
std::string piece_name(const char* stem, std::size_t index, int piece) {
  return fmt::format("{}_{:06d}_r{}.vtu", stem, index, piece);
}

}  // namespace

// --- .pvd collections ---------------------------------------------------------------------

void write_pvd(const fs::path& file, const std::vector<SeriesEntry>& entries) {
  std::string text = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"{}\" "
      "header_type=\"UInt64\">\n  <Collection>\n",
      std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  // "{}" prints the shortest text that reads back as the same double: times round-trip.
  for (const SeriesEntry& e : entries)
    text += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                        e.time, xml_escape(e.file));
  text += "  </Collection>\n</VTKFile>\n";
  AtomicFile out(file, /*overwrite=*/true);
  out.write(text);
  out.commit();
}

std::vector<SeriesEntry> read_pvd(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot read '{}'", file.string()));
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw Error(fmt::format("cannot read '{}'", file.string()));
  return parse_pvd(text, file.string());
}

std::vector<SeriesEntry> parse_pvd(std::string_view text, std::string_view source) {
  const std::size_t root = text.find("<VTKFile");
  std::string type;
  if (root == std::string::npos ||
      !attribute(text.substr(root, text.find('>', root) - root), "type", type) ||
      type != "Collection")
    throw Error(fmt::format("'{}' is not a VTK collection (.pvd): no <VTKFile type=\"Collection\">",
                            source));
  if (text.find("</VTKFile>") == std::string::npos)
    throw Error(fmt::format("'{}' is truncated: no closing </VTKFile>", source));
  std::vector<SeriesEntry> out;
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos;
       at = text.find("<DataSet", at + 1)) {
    const std::size_t end = text.find('>', at);
    if (end == std::string::npos)
      throw Error(fmt::format("'{}': unterminated <DataSet> element", source));
    const std::string_view elem = text.substr(at, end - at);
    const std::size_t line = 1 + static_cast<std::size_t>(
                                     std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    SeriesEntry e;
    std::string t;
    if (!attribute(elem, "timestep", t) || !attribute(elem, "file", e.file))
      throw Error(
          fmt::format("'{}' line {}: a DataSet needs timestep and file attributes", source, line));
    char* stop = nullptr;
    e.time = std::strtod(t.c_str(), &stop);
    if (t.empty() || stop != t.c_str() + t.size())
      throw Error(fmt::format("'{}' line {}: timestep \"{}\" is not a number", source, line, t));
    if (!std::isfinite(e.time))
      throw Error(fmt::format("'{}' line {}: timestep \"{}\" is not finite", source, line, t));
    if (e.file.empty())
      throw Error(fmt::format("'{}' line {}: a DataSet's file is empty", source, line));
    out.push_back(std::move(e));
  }
  return out;
}

// --- level sizes ---------------------------------------------------------------

void write_levels_json(const fs::path& file, const DetectStats& stats, bool overwrite) {
  using json = nlohmann::ordered_json;
  json levels = json::array();
  for (const LevelStats& l : stats.levels)
    levels.push_back(json{{"cell_size", l.cell_size},
                          {"cell_edge", json::array({l.cell_edge[0], l.cell_edge[1],
                                                     l.cell_edge[2]})},
                          {"native", l.native},
                          {"target", l.target},
                          {"native_cells", l.native_cells},
                          {"target_cells", l.target_cells},
                          {"entries", l.entries},
                          {"pairs", l.pairs}});
  const json doc{{"method", stats.method}, {"n", stats.n}, {"levels", levels}};
  AtomicFile out(file, overwrite);
  out.write(doc.dump(2) + "\n");
  out.commit();
}

// --- the series -----------------------------------------------------------------------------

VtuSeries::VtuSeries(fs::path dir, const dem::PackingBox& box, SeriesOptions options)
    : dir_(std::move(dir)), options_(options), box_(box) {
  make_dir(dir_ / "frames");
  if (options_.contacts) make_dir(dir_ / "contacts");
  const bool lists = options_.piece == 0;  // this object writes the shared files
  if (lists) detail::write_box_vtu(dir_ / "box.vtu", box_);
  if (options_.resume) {
    if (fs::exists(dir_ / kSeries)) frames_ = read_pvd(dir_ / kSeries);
    if (options_.contacts && fs::exists(dir_ / kContacts)) contacts_ = read_pvd(dir_ / kContacts);
    written_ = frames_.size();
    trim_pending_ = true;
  } else if (lists) {
    // A fresh series: an old collection in the folder must not list files about to be
    // overwritten.
    write_pvd(dir_ / kSeries, frames_);
    if (options_.contacts) write_pvd(dir_ / kContacts, contacts_);
  }
}

VtuSeries::~VtuSeries() {
  wait_pending();
  if (error_) {
    try {
      std::rethrow_exception(error_);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mgcd: a ParaView frame in '%s' was not written: %s\n",
                   dir_.string().c_str(), e.what());
    } catch (...) {
      std::fprintf(stderr, "mgcd: a ParaView frame in '%s' was not written\n",
                   dir_.string().c_str());
    }
  }
}

void VtuSeries::wait_pending() {
  if (!pending_.valid()) return;
  try {
    pending_.get();
  } catch (...) {
    error_ = std::current_exception();
  }
}

void VtuSeries::rethrow_error() {
  if (!error_) return;
  std::exception_ptr e = std::exchange(error_, nullptr);
  try {
    std::rethrow_exception(e);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& x) {
    throw Error(fmt::format("writing a frame of '{}': {}", dir_.string(), x.what()));
  }
}

std::size_t VtuSeries::next_frame(double t) {
  if (trim_pending_) {
    // Resume: the old run's frames from this time on are superseded by the new ones.
    std::erase_if(frames_, [t](const SeriesEntry& e) { return !(e.time < t); });
    std::erase_if(contacts_, [t](const SeriesEntry& e) { return !(e.time < t); });
    next_index_ = frames_.size();
    written_ = frames_.size();
    trim_pending_ = false;
  }
  return next_index_++;
}

void VtuSeries::write_frame(const dem::Simulation& sim) {
  if (options_.pieces > 1)
    throw Error("VtuSeries::write_frame on a series of pieces (write_piece, list_pieces)");
  // A fresh snapshot per frame, freed as soon as its files are written: frames are thousands
  // of steps apart, so copying into new pages costs little, and the run does not carry a
  // frame's copy of the particles (about 140 bytes a particle) from one frame to the next.
  auto frame = std::make_unique<detail::FrameData>();
  detail::snapshot(sim, options_.contacts, *frame);
  wait_pending();
  rethrow_error();
  const std::size_t index = next_frame(frame->time);
  auto write = [this, frame = std::move(frame), index]() mutable {
    const SeriesEntry entry{frame->time, frame_name("frames", "frame", index)};
    detail::write_particles_vtu(dir_ / entry.file, *frame);
    SeriesEntry contact_entry{frame->time, frame_name("contacts", "contacts", index)};
    const bool with_contacts = frame->with_contacts;
    if (with_contacts) detail::write_contacts_vtu(dir_ / contact_entry.file, *frame);
    frame.reset();
    // Only now, with the frame's files complete, do the collections list them.
    frames_.push_back(entry);
    try {
      write_pvd(dir_ / kSeries, frames_);
    } catch (...) {
      frames_.pop_back();
      throw;
    }
    written_.fetch_add(1);
    if (with_contacts) {
      contacts_.push_back(std::move(contact_entry));
      try {
        write_pvd(dir_ / kContacts, contacts_);
      } catch (...) {
        contacts_.pop_back();
        throw;
      }
    }
  };
  try {
    pending_ = std::async(std::launch::async, std::move(write));
  } catch (const std::system_error& e) {
    throw Error(fmt::format("cannot start the frame writer of '{}': {}", dir_.string(), e.what()));
  }
}

void VtuSeries::flush() {
  wait_pending();
  rethrow_error();
}

void VtuSeries::write_piece(const dem::Simulation& sim, std::span<const std::uint8_t> owned) {
  if (options_.pieces <= 1) throw Error("VtuSeries::write_piece on a series of whole frames");
  if (owned.size() != sim.particles().size())
    throw Error(fmt::format("a frame piece of '{}' needs one owned flag per particle ({} for {})",
                            dir_.string(), owned.size(), sim.particles().size()));
  detail::FrameData frame;  // (freed when the piece is written, as write_frame's)
  detail::snapshot(sim, options_.contacts, frame, owned);
  const std::size_t index = next_frame(frame.time);
  detail::write_particles_vtu(dir_ / "frames" / piece_name("frame", index, options_.piece), frame);
  if (frame.with_contacts)
    detail::write_contacts_vtu(dir_ / "contacts" / piece_name("contacts", index, options_.piece),
                               frame);
  unlisted_ = PieceFrame{frame.time, index, frame.with_contacts};
}

void VtuSeries::list_pieces() {
  if (!unlisted_) throw Error(fmt::format("no frame piece of '{}' to list", dir_.string()));
  const PieceFrame f = *std::exchange(unlisted_, std::nullopt);
  const SeriesEntry entry{f.time, frame_name("frames", "frame", f.index, "pvtu")};
  const SeriesEntry contact_entry{f.time, frame_name("contacts", "contacts", f.index, "pvtu")};
  if (options_.piece == 0) {
    std::vector<std::string> frame_pieces, contact_pieces;
    for (int r = 0; r < options_.pieces; ++r) {
      frame_pieces.push_back(piece_name("frame", f.index, r));
      contact_pieces.push_back(piece_name("contacts", f.index, r));
    }
    detail::write_particles_pvtu(dir_ / entry.file, frame_pieces);
    if (f.with_contacts) detail::write_contacts_pvtu(dir_ / contact_entry.file, contact_pieces);
    std::vector<SeriesEntry> frames = frames_, contacts = contacts_;
    frames.push_back(entry);
    contacts.push_back(contact_entry);
    write_pvd(dir_ / kSeries, frames);
    if (f.with_contacts) write_pvd(dir_ / kContacts, contacts);
  }
  frames_.push_back(entry);
  if (f.with_contacts) contacts_.push_back(contact_entry);
  written_.fetch_add(1);
}

std::size_t VtuSeries::frames_written() const noexcept { return written_.load(); }

bool VtuSeries::lists_frame_at(double time) const {
  return std::any_of(frames_.begin(), frames_.end(),
                     [time](const SeriesEntry& e) { return e.time == time; });
}

}  // namespace mgcd::io
