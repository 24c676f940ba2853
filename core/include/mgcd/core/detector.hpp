#pragma once
/// The one interface every contact detector implements, and the statistics it reports.
///
/// Threading contract: a Detector object is used by one caller at a time (it owns reusable
/// scratch buffers). A call runs in parallel on the caller's oneTBB arena, so the thread count is
/// whatever the caller set (see mgcd::par::ThreadLimit in parallel.hpp). The output does not
/// depend on the thread count: it is the set of overlapping pairs sorted by (i, j).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"
#include "mgcd/core/pair_filter.hpp"
#include "mgcd/core/status.hpp"

namespace mgcd {

/// What one grid level of a call did. For single-level methods there is one entry.
struct LevelStats {
  double cell_size = 0.0;          ///< Requested cell edge (largest native box side, with margin).
  Vec3 cell_edge{0.0, 0.0, 0.0};   ///< Actual cell edge per axis (periodic axes divide the period).
  std::size_t native = 0;          ///< Objects whose own level this is.
  std::size_t target = 0;          ///< Objects tested against this level's natives (incl. native).
  std::size_t native_cells = 0;    ///< Non-empty cells holding native objects.
  std::size_t target_cells = 0;    ///< Non-empty cells holding finer target objects.
  std::size_t entries = 0;         ///< Cell entries stored (boxing: big objects are many entries).
  std::size_t pairs = 0;           ///< Overlapping pairs found on this level.
};

/// Wall seconds per phase of one call.
struct PhaseSeconds {
  double validate = 0.0;  ///< Input checks, sizes.
  double bin = 0.0;       ///< Cell keys, sort, CSR build.
  double scan = 0.0;      ///< Pair tests over the stencils.
  double merge = 0.0;     ///< Concatenating per-worker buffers and sorting the pairs.
  double total = 0.0;
};

struct DetectStats {
  std::string method;
  std::size_t n = 0;
  std::size_t pairs = 0;
  std::size_t candidates = 0;      ///< Box-box tests done (the work the grid could not avoid).
  std::vector<LevelStats> levels;
  PhaseSeconds seconds;
  /// Bytes held by the detector's scratch buffers after the call (capacity, counted), plus the
  /// output's capacity. Monotone over the detector's lifetime: buffers are reused, not freed.
  std::size_t peak_bytes = 0;
};

class Detector {
 public:
  virtual ~Detector() = default;

  /// Short method name as the CLI spells it ("mgcd", "nbs", ...).
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;

  /// Finds every pair of overlapping boxes. `out` is replaced by the pairs sorted by (i, j),
  /// i < j, each once, with the minimum-image shift on periodic axes. On a bad input it returns
  /// the error (naming the first bad box) and leaves `out` empty.
  [[nodiscard]] virtual Status detect(std::span<const Aabb> boxes, const Domain& domain,
                                      PairList& out) = 0;

  /// detect(), keeping only the pairs `filter` keeps (the same order): the pairs of detect()'s
  /// output for which the filter says yes. stats().pairs still counts every box pair found. This
  /// default filters detect()'s output; a detector may instead filter the pairs before it sorts
  /// them (Multigrid, single insert), which sorts and stores fewer.
  [[nodiscard]] virtual Status detect_filtered(std::span<const Aabb> boxes, const Domain& domain,
                                               const PairFilter& filter, PairList& out);

  /// Statistics of the last successful call.
  [[nodiscard]] const DetectStats& stats() const noexcept { return stats_; }

  /// The grid level each box of the last successful call is native to: out[i] for box i, an
  /// index into stats().levels (0 = coarsest). Methods with one level (nbs) or none (brute)
  /// give 0 for every box. Valid until the next call; O(N), for output (a frame's grid_level),
  /// not for a hot loop.
  virtual void native_levels(std::vector<std::uint8_t>& out) const { out.assign(stats_.n, 0); }

 protected:
  /// Clears the statistics for a new call, keeping their buffers (no allocation when warm).
  void reset_stats(std::size_t n) {
    stats_.method.assign(name());
    stats_.n = n;
    stats_.pairs = stats_.candidates = stats_.peak_bytes = 0;
    stats_.levels.clear();
    stats_.seconds = PhaseSeconds{};
  }
  DetectStats stats_;
};

/// Detector choice, as the CLI names them.
enum class Method {
  kMultigrid,              ///< "mgcd": the paper's MGCD, every smaller object re-binned per level.
  kMultigridSingleInsert,  ///< "mgcd-single-insert": each object binned once (HGrid-style queries).
  kSingleGrid,             ///< "nbs": one grid, cell = largest object.
  kMultilevelBoxing,       ///< "boxing": Iwai et al.; big objects registered in the fine cells.
  kBruteForce,             ///< "brute": O(N^2) oracle.
};

[[nodiscard]] std::string_view method_name(Method m) noexcept;
/// Parses a CLI method name; returns false when the name is unknown.
[[nodiscard]] bool parse_method(std::string_view name, Method& out) noexcept;

/// How the level plan is made (Multigrid, MultilevelBoxing).
struct LevelPlanOptions {
  /// Automatic plan by cost model (default): from a histogram of the box sizes, the candidate
  /// plan (geometric ratios 1.5 .. 64, a single level, thresholds in the gaps of the size
  /// distribution) of least estimated cost (paper Eq. 8 made concrete: binning, stencil
  /// windows and box tests per level). When false: geometric spacing with `ratio`.
  bool cost_model = true;
  /// Geometric spacing of the level thresholds when not by cost model: C^{m+1} = C^m / ratio
  /// (> 1). Levels that end up without native objects are dropped, so a bimodal input gets
  /// exactly the paper's two levels C_b = W_b, C_s = W_s.
  double ratio = 2.0;
  /// Explicit level thresholds, strictly decreasing and positive: object i belongs to the first
  /// level m with s_i >= sizes[m] (level 0 takes everything >= sizes[0]; the last level takes
  /// the rest). Empty: automatic.
  std::vector<double> thresholds;
};

/// Cell storage of one grid level.
enum class CellStorage {
  kSorted,  ///< NBS-style: keys radix-sorted into CSR, neighbours found by monotone cursors.
  kHash,    ///< Hash map of non-empty cells (open addressing), one lookup per neighbour cell.
};

struct DetectorOptions {
  LevelPlanOptions plan;
  CellStorage storage = CellStorage::kSorted;
  /// Multigrid only: run the levels as concurrent tasks. Keeps every level's grid alive at once
  /// (memory grows with the level count); the default keeps one level alive at a time.
  bool concurrent_levels = false;
  /// MultilevelBoxing only: refuse (kResourceLimit) a level whose big objects would take more
  /// cell registrations than this (16 bytes each, twice for the sort).
  std::uint64_t boxing_max_entries = std::uint64_t{1} << 28;
};

[[nodiscard]] std::unique_ptr<Detector> make_detector(Method method,
                                                      const DetectorOptions& options = {});

}  // namespace mgcd
