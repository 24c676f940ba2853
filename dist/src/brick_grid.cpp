#include "mgcd/dist/brick_grid.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mgcd::dist {

GridDims parse_decomposition(std::string_view text, std::string& error) {
  error.clear();
  if (text == "auto") return {0, 0, 0};
  GridDims d{0, 0, 0};
  std::size_t at = 0;
  for (int a = 0; a < 3; ++a) {
    const std::size_t end = a < 2 ? text.find('x', at) : text.size();
    if (end == std::string_view::npos) break;
    const std::string_view part = text.substr(at, end - at);
    int v = 0;
    const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc{} || p != part.data() + part.size() || v < 1) {
      d = {0, 0, 0};
      break;
    }
    d[static_cast<std::size_t>(a)] = v;
    at = end + 1;
  }
  if (d[2] == 0) {
    error = "decomposition '" + std::string(text) +
            "': expected PxQxR with positive integers (e.g. 2x2x1) or auto";
    return {0, 0, 0};
  }
  return d;
}

GridDims auto_dims(const PackingBox& box, int ranks) {
  GridDims best{ranks, 1, 1};
  double best_area = std::numeric_limits<double>::infinity();
  for (int p = ranks; p >= 1; --p) {
    if (ranks % p != 0) continue;
    const int q = ranks / p;
    // Cut area per unit height: a side cut P > 1 times (periodic) has P cuts of length ly.
    const double area = (p > 1 ? p * box.ly : 0.0) + (q > 1 ? q * box.lx : 0.0);
    if (area < best_area) {
      best_area = area;
      best = {p, q, 1};
    }
  }
  return best;
}

BrickGrid::BrickGrid(const PackingBox& box, GridDims dims) : box_(box), dims_(dims) {
  for (int d : dims)
    if (d < 1) throw std::invalid_argument("BrickGrid: every axis needs at least one brick");
  for (int a = 0; a < 3; ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    const double l = length(a);
    std::vector<double>& c = cuts_[k];
    c.resize(static_cast<std::size_t>(dims[k]) + 1);
    for (int i = 0; i <= dims[k]; ++i) c[static_cast<std::size_t>(i)] = l * i / dims[k];
    c.back() = l;
  }
  update_widths();
}

double BrickGrid::length(int a) const noexcept {
  return a == 0 ? box_.lx : a == 1 ? box_.ly : box_.height;
}

void BrickGrid::update_widths() noexcept {
  for (std::size_t k = 0; k < 3; ++k) {
    double w = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < cuts_[k].size(); ++i)
      w = std::min(w, cuts_[k][i + 1] - cuts_[k][i]);
    min_width_[k] = w;
  }
}

void BrickGrid::set_cuts(int axis, std::vector<double> cuts) {
  if (axis < 0 || axis > 2)
    throw std::invalid_argument("BrickGrid: no axis " + std::to_string(axis));
  const std::size_t k = static_cast<std::size_t>(axis);
  const std::size_t n = static_cast<std::size_t>(dims_[k]);
  if (cuts.size() != n + 1 || cuts.front() != 0.0 || cuts.back() != length(axis))
    throw std::invalid_argument("BrickGrid: axis " + std::to_string(axis) + " needs " +
                                std::to_string(n + 1) + " cuts from 0 to the box's side");
  for (std::size_t i = 0; i < n; ++i)
    if (!(cuts[i] < cuts[i + 1]))
      throw std::invalid_argument("BrickGrid: the cuts of axis " + std::to_string(axis) +
                                  " must increase");
  cuts_[k] = std::move(cuts);
  update_widths();
}

std::array<int, 3> BrickGrid::brick_of_rank(int rank) const noexcept {
  return {rank % dims_[0], (rank / dims_[0]) % dims_[1], rank / (dims_[0] * dims_[1])};
}

double BrickGrid::wrapped(int a, double u) const noexcept {
  if (a == 2) return u;
  const double l = a == 0 ? box_.lx : box_.ly;
  if (u >= 0.0 && u < l) return u;
  double w = u - l * std::floor(u / l);
  if (w >= l) w = 0.0;
  return w;
}

std::array<int, 3> BrickGrid::brick_of(const Vec3d& x) const noexcept {
  std::array<int, 3> b{};
  for (int a = 0; a < 3; ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    const double u = wrapped(a, x[a]);
    // (a NaN centre goes to brick 0: the stability guard reports it.) Brick c holds
    // [cuts[c], cuts[c + 1]); z below 0 is the bottom layer's, above the height the top's.
    const std::vector<double>& c = cuts_[k];
    if (!(u == u)) continue;
    const auto inner_end = c.end() - 1;
    b[k] = static_cast<int>(std::upper_bound(c.begin() + 1, inner_end, u) - (c.begin() + 1));
  }
  return b;
}

double BrickGrid::axis_distance(int a, double u, int c) const noexcept {
  const std::size_t k = static_cast<std::size_t>(a);
  const int n = dims_[k];
  // The bottom and top layers reach to -inf and +inf in z.
  double lo = cuts_[k][static_cast<std::size_t>(c)], hi = cuts_[k][static_cast<std::size_t>(c) + 1];
  if (a == 2) {
    if (c == 0) lo = -std::numeric_limits<double>::infinity();
    if (c == n - 1) hi = std::numeric_limits<double>::infinity();
    return u < lo ? lo - u : u > hi ? u - hi : 0.0;
  }
  if (n == 1) return 0.0;
  const double l = length(a);
  const double w = wrapped(a, u);
  if (w >= lo && w < hi) return 0.0;
  // Up to lo (through the seam when w > lo) and down to hi (likewise when w < hi).
  const double up = w < lo ? lo - w : lo + l - w;
  const double down = w >= hi ? w - hi : w + l - hi;
  return std::min(up, down);
}

double BrickGrid::distance(const Vec3d& x, int rank) const noexcept {
  const std::array<int, 3> b = brick_of_rank(rank);
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double d = axis_distance(a, x[a], b[static_cast<std::size_t>(a)]);
    d2 += d * d;
  }
  return std::sqrt(d2);
}

void BrickGrid::ghost_ranks_brute(const Vec3d& x, double w, std::vector<int>& out) const {
  out.clear();
  const int own = owner(x);
  for (int r = 0; r < ranks(); ++r)
    if (r != own && distance(x, r) <= w) out.push_back(r);
}

void BrickGrid::ghost_ranks(const Vec3d& x, double w, std::vector<int>& out) const {
  out.clear();
  const std::array<int, 3> own = brick_of(x);
  // Most centres lie deeper than w inside their brick on every cut axis: no ghost anywhere.
  bool deep = true;
  for (int a = 0; a < 3 && deep; ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    if (dims_[k] == 1) continue;
    const double u = wrapped(a, x[a]);
    const std::vector<double>& c = cuts_[k];
    const auto b = static_cast<std::size_t>(own[k]);
    const bool open_below = a == 2 && b == 0, open_above = a == 2 && b + 1 == c.size() - 1;
    if ((!open_below && u - c[b] <= w) || (!open_above && c[b + 1] - u <= w)) deep = false;
  }
  if (deep) return;
  // Per axis, the brick indices within w: a run around the own brick (wrapping on x and y),
  // each with its axis distance; then the Euclidean test on the product.
  // (Kept per thread: a build asks once per owned particle, and a fresh vector per axis each
  // time cost more than the test.)
  thread_local std::array<std::vector<std::pair<int, double>>, 3> near;
  for (int a = 0; a < 3; ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    const int n = dims_[k];
    auto& v = near[k];
    v.clear();
    v.emplace_back(own[k], axis_distance(a, x[a], own[k]));
    // Bricks reachable: at most ceil(w / narrowest) + 1 steps each way, and no brick twice.
    const double steps = std::ceil(w / min_width_[k]) + 1.0;
    const int reach = steps >= n ? n : static_cast<int>(steps);
    for (int s = 1; s <= reach; ++s) {
      for (int dir : {-1, 1}) {
        int c = own[k] + dir * s;
        if (a == 2) {
          if (c < 0 || c >= n) continue;
        } else {
          c = ((c % n) + n) % n;
        }
        const bool seen =
            std::any_of(v.begin(), v.end(), [&](const auto& e) { return e.first == c; });
        if (seen) continue;
        const double d = axis_distance(a, x[a], c);
        if (d <= w) v.emplace_back(c, d);
      }
    }
  }
  for (const auto& [cz, dz] : near[2])
    for (const auto& [cy, dy] : near[1])
      for (const auto& [cx, dx] : near[0]) {
        const std::array<int, 3> b{cx, cy, cz};
        if (b == own) continue;
        if (std::sqrt(dx * dx + dy * dy + dz * dz) <= w) out.push_back(rank_of(b));
      }
  std::sort(out.begin(), out.end());
}

}  // namespace mgcd::dist
