#pragma once
/// The spatial decomposition of a packing box over ranks: a P x Q x R grid of bricks.
///
/// Rank of brick (a, b, c): a + P (b + Q c). Bricks split x and y over the periodic sides
/// [0, lx) and [0, ly) and z over [0, height), evenly unless a balancer moved the cuts
/// (BrickGrid::set_cuts); the bottom layer of bricks also
/// holds the centres below 0 and the top layer those above the height (the box is open at the
/// top). A particle belongs to the brick of its centre (x, y taken periodically), and is a ghost
/// on every other rank whose brick lies within its shell width w of its centre (Euclidean
/// distance, x and y as minimum images). The caller picks w (ghost_rule.hpp: a particle's listed
/// reach plus the largest partner reach the brick shell covers plus the skin). A ghost reaches
/// every rank within w, however many bricks that spans.
///
/// Pure functions of their arguments: every rank computes the same owner and ghost ranks.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dist {

using dem::PackingBox;
using dem::Vec3d;

/// Bricks per axis.
using GridDims = std::array<int, 3>;

/// "PxQxR" (positive integers, e.g. "4x2x1") -> dims; "auto" -> {0, 0, 0} (choose with
/// auto_dims). Anything else: `error` names the text and what is wrong, dims {0, 0, 0}.
[[nodiscard]] GridDims parse_decomposition(std::string_view text, std::string& error);

/// The grid `auto` picks for `ranks`: columns (R = 1; gravity packs the bed at the bottom, so
/// z cuts would leave the upper ranks empty once it settles), P x Q = ranks with the least cut
/// area between columns (a periodic side cut P > 1 times has P cuts), ties to the larger P.
[[nodiscard]] GridDims auto_dims(const PackingBox& box, int ranks);

class BrickGrid {
 public:
  /// dims: each >= 1, the bricks of equal size. Throws std::invalid_argument otherwise.
  BrickGrid(const PackingBox& box, GridDims dims);

  /// The brick boundaries along an axis (0 x, 1 y, 2 z): dims[axis] + 1 increasing values from
  /// 0 to the box's side (lx, ly, height); brick c spans [cuts[c], cuts[c + 1]). A load balancer
  /// moves them (balance.hpp); the state never depends on where they are.
  [[nodiscard]] const std::vector<double>& cuts(int axis) const noexcept {
    return cuts_[static_cast<std::size_t>(axis)];
  }
  /// Throws std::invalid_argument unless `cuts` is as cuts() describes.
  void set_cuts(int axis, std::vector<double> cuts);

  [[nodiscard]] const PackingBox& box() const noexcept { return box_; }
  [[nodiscard]] const GridDims& dims() const noexcept { return dims_; }
  [[nodiscard]] int ranks() const noexcept { return dims_[0] * dims_[1] * dims_[2]; }
  [[nodiscard]] int rank_of(const std::array<int, 3>& brick) const noexcept {
    return brick[0] + dims_[0] * (brick[1] + dims_[1] * brick[2]);
  }
  [[nodiscard]] std::array<int, 3> brick_of_rank(int rank) const noexcept;
  /// The brick of a centre (x, y wrapped periodically).
  [[nodiscard]] std::array<int, 3> brick_of(const Vec3d& x) const noexcept;
  [[nodiscard]] int owner(const Vec3d& x) const noexcept { return rank_of(brick_of(x)); }
  /// The ranks other than the owner that hold x as a ghost under shell width w, ascending.
  /// Walks only the bricks within w along each axis.
  void ghost_ranks(const Vec3d& x, double w, std::vector<int>& out) const;
  /// The brute-force twin of ghost_ranks: every rank's brick tested.
  void ghost_ranks_brute(const Vec3d& x, double w, std::vector<int>& out) const;
  /// Distance from x to rank's brick (x, y as minimum images; 0 inside).
  [[nodiscard]] double distance(const Vec3d& x, int rank) const noexcept;

 private:
  /// Distance along axis a from coordinate u to brick index c of that axis.
  [[nodiscard]] double axis_distance(int a, double u, int c) const noexcept;
  [[nodiscard]] double wrapped(int a, double u) const noexcept;
  [[nodiscard]] double length(int a) const noexcept;
  void update_widths() noexcept;

  PackingBox box_;
  GridDims dims_;
  std::array<std::vector<double>, 3> cuts_;  ///< Per axis: dims + 1 boundaries.
  std::array<double, 3> min_width_{};        ///< Per axis: the narrowest brick.
};

}  // namespace mgcd::dist
