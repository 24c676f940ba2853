#pragma once
/// A run's ParaView output: one .vtu file per frame, a .pvd collection with the simulated time of
/// every frame, the packing box, optionally the contact network, and the multigrid's level sizes.
///
/// Folder layout (everything below `dir`):
///   box.vtu                     the packing box [0, lx] x [0, ly] x [0, height], one hexahedron
///                               (show it as "Outline"); field data lx, ly, height
///   series.pvd                  the particle frames, with the real time of each
///   frames/frame_%06d.vtu       one frame (below)
///   contacts.pvd                (options.contacts) the contact frames
///   contacts/contacts_%06d.vtu  one contact network (below)
///
/// A frame holds one point per particle (slot order) and one VTK_VERTEX cell per point. Point
/// arrays: id (Int64, the stable particle id), radius (Float64, current radius, m), type (UInt32,
/// species), velocity (3 x Float64, m/s), omega (3 x Float64, rad/s), force (3 x Float64, N, of
/// the last force evaluation, gravity included), coordination (UInt32: touching contacts, pairs
/// plus 1 for the bottom wall), grid_level (UInt8: the multigrid level the particle's box was
/// native to at the last neighbour build, as the detector assigned it: an index into
/// DetectStats::levels and levels.json, 0 = coarsest; Simulation::native_levels). Field data:
/// TimeValue (Float64, s) and step (Int64).
///
/// A contact frame holds one VTK_LINE per touching contact: from the centre of i to the centre
/// of j's periodic image seen from i (x_j + shift L, as ContactRecord::shift says), or, for a
/// wall contact, to the wall point (x_i, y_i, 0) below the particle. Cell data: normal_force
/// (Float64, N, > 0 repulsive, as applied in the last step), overlap (Float64, m), id_i and id_j
/// (Int64 particle ids; id_j = -1 for the wall). Field data TimeValue and step, as the frame's.
///
/// Every .vtu is VTK XML, appended raw binary (no base64), LZ4-compressed, UInt64 headers. Every
/// file is written to a temporary name beside it and renamed into place (AtomicFile); the .pvd
/// files are rewritten the same way after each frame is complete, listing only complete frames,
/// so a run killed at any moment leaves a valid series that ParaView opens.
///
/// Earlier files of the same names in `dir` are overwritten (deciding whether `dir` may be used
/// is the caller's job, e.g. mgcd-pack's --force), except that SeriesOptions::resume keeps the
/// frames an interrupted run already listed.
///
/// Threading contract: a VtuSeries is used by one thread (the step loop). write_frame copies
/// what the frame needs in the caller's thread and hands the file writes to one background
/// thread, so the caller may step the simulation on while the frame is written; at most one
/// frame is in flight.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <future>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mgcd/core/detector.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/simulation.hpp"

namespace mgcd::io {

struct SeriesOptions {
  bool contacts = false;  ///< Also write the contact network per frame (lines, normal force).
  /// Continue the series an earlier (interrupted) run left in `dir`, e.g. on --resume: the
  /// frames listed in its series.pvd (and contacts.pvd) whose time is before the first frame
  /// this object writes stay listed, and new frames are numbered after them. A frame of the old
  /// run at or after that time is dropped from the collection (its file is overwritten in turn).
  /// Without an old series.pvd this is a fresh series.
  bool resume = false;
  /// A distributed run: `pieces` ranks (> 1) write each frame together, this one as `piece`.
  /// Each rank writes its particles as frames/frame_%06d_r<piece>.vtu (write_piece); piece 0
  /// writes box.vtu, frames/frame_%06d.pvtu naming every piece, and the collections
  /// (list_pieces), which then list the .pvtu (contacts the same way). 1: write_frame.
  int piece = 0;
  int pieces = 1;
};

/// One entry of a .pvd collection.
struct SeriesEntry {
  double time = 0.0;  ///< TimeValue (s).
  std::string file;   ///< Relative to the .pvd's folder, with '/' separators.
};

class VtuSeries {
 public:
  /// Creates the series in `dir` (created if missing) and writes box.vtu at once. Frames go to
  /// dir/frames/frame_%06d.vtu, the collection to dir/series.pvd; contacts (if on) to
  /// dir/contacts/contacts_%06d.vtu with dir/contacts.pvd. Throws Error when a folder or the
  /// box file cannot be written, or (resume) when an old series.pvd cannot be read.
  VtuSeries(std::filesystem::path dir, const dem::PackingBox& box, SeriesOptions options = {});
  /// Waits for the pending frame. Never throws: a write error not yet reported is printed to
  /// stderr.
  ~VtuSeries();
  VtuSeries(const VtuSeries&) = delete;
  VtuSeries& operator=(const VtuSeries&) = delete;

  /// Copies what the frame needs from `sim` (in the caller's thread), then writes the frame on
  /// the background thread and returns; waits only when the previous frame is still being
  /// written. Throws Error if an earlier background write failed (that frame is not listed);
  /// each failure is reported once, and the series goes on with the next frame.
  void write_frame(const dem::Simulation& sim);
  /// Waits for the pending frame; rethrows its write error (Error) if it failed.
  void flush();
  /// pieces > 1: this rank's piece of the next frame (the particles with owned[k] != 0, and
  /// the contacts whose i-end is one of them), written before it returns; nothing is listed
  /// yet. Throws Error. Every rank writes its piece of every frame, then, once all pieces are
  /// complete (the caller's agreement), every rank calls list_pieces.
  void write_piece(const dem::Simulation& sim, std::span<const std::uint8_t> owned);
  /// pieces > 1: lists the frame of the last write_piece: piece 0 writes its .pvtu and
  /// rewrites the collections; every rank counts it. Throws Error.
  void list_pieces();
  /// Frames complete and listed in series.pvd (including those kept by resume). Any thread.
  [[nodiscard]] std::size_t frames_written() const noexcept;
  /// Whether series.pvd lists a frame of simulated time `time` (s), exactly. Caller's thread,
  /// before the first write_frame: a resumed run asks whether the old run's collection lists
  /// the checkpoint's frame (a kill between the checkpoint and the frame's listing loses it).
  [[nodiscard]] bool lists_frame_at(double time) const;

  [[nodiscard]] const std::filesystem::path& dir() const noexcept { return dir_; }

 private:
  void wait_pending();
  void rethrow_error();
  /// The index of the next frame, at simulated time t (resume: drops the old frames from t on).
  std::size_t next_frame(double t);

  std::filesystem::path dir_;
  SeriesOptions options_;
  dem::PackingBox box_;
  // Owned by the background task while a frame is in flight, by the caller otherwise.
  std::vector<SeriesEntry> frames_, contacts_;
  std::size_t next_index_ = 0;
  bool trim_pending_ = false;  ///< resume: the old frames at or after the first new one go.
  std::future<void> pending_;
  /// pieces > 1: the frame written by write_piece and not yet listed.
  struct PieceFrame {
    double time = 0.0;
    std::size_t index = 0;
    bool with_contacts = false;
  };
  std::optional<PieceFrame> unlisted_;
  std::atomic<std::size_t> written_{0};
  std::exception_ptr error_;
};

/// Level sizes of the multigrid, once per run, as JSON (AtomicFile): {"method", "n", "levels":
/// [{"cell_size", "cell_edge": [x, y, z], "native", "target", "native_cells", "target_cells",
/// "entries", "pairs"}]}. Throws Error when `file` exists and !overwrite, or the write fails.
void write_levels_json(const std::filesystem::path& file, const DetectStats& stats, bool overwrite);

/// Writes `entries` as a .pvd collection at `file` (temporary file + rename).
void write_pvd(const std::filesystem::path& file, const std::vector<SeriesEntry>& entries);
/// The entries of a .pvd collection, in file order (what write_pvd writes; other VTK writers'
/// collections too, as long as each DataSet element has timestep and file attributes). Throws
/// Error naming the file when it cannot be read or parsed.
[[nodiscard]] std::vector<SeriesEntry> read_pvd(const std::filesystem::path& file);
/// The same over the file's text in memory; `source` names it in messages.
[[nodiscard]] std::vector<SeriesEntry> parse_pvd(std::string_view text, std::string_view source);

}  // namespace mgcd::io
