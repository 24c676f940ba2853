#include "mgcd/dist/ghost_rule.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mgcd/dist/global_decisions.hpp"

namespace mgcd::dist {

namespace {

// Slack on every reach test: the grid's distance to a brick and the list's reach are computed
// differently, so a pair exactly at its reach must not fall outside by a rounding.
constexpr double kSlack = 1.0 + 1e-9;

// A big sphere as it travels (Eigen's vector is not trivially copyable).
struct BigRecord {
  double x[3];
  double reach;
  std::int32_t rank;
};

double min_image(double d, double l) { return d - l * std::round(d / l); }

double distance(const PackingBox& box, const Vec3d& a, const Vec3d& b) {
  const double dx = min_image(a.x() - b.x(), box.lx), dy = min_image(a.y() - b.y(), box.ly);
  const double dz = a.z() - b.z();
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The owned centres binned in cells at least `size` wide (x and y periodic, z over the
// centres' range): the particles within `size` of a point lie in its cell and the 26 around.
class CellList {
 public:
  CellList(const PackingBox& box, std::span<const Vec3d> x, double size) : box_(box) {
    double z0 = 0.0, z1 = 0.0;
    if (!x.empty()) z0 = z1 = x.front().z();
    for (const Vec3d& p : x) {
      z0 = std::min(z0, p.z());
      z1 = std::max(z1, p.z());
    }
    z0_ = z0;
    const auto cells = [](double length, double s) {
      return std::max(1, static_cast<int>(std::min(1024.0, std::floor(length / s))));
    };
    n_ = {cells(box.lx, size), cells(box.ly, size), cells(z1 - z0, size) + 1};
    w_ = {box.lx / n_[0], box.ly / n_[1], size};
    start_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
    std::vector<std::size_t> cell(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      cell[k] = index(cell_of(x[k]));
      ++start_[cell[k] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    slots_.resize(x.size());
    std::vector<std::uint32_t> at(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < x.size(); ++k) slots_[at[cell[k]]++] = static_cast<std::uint32_t>(k);
  }

  // Calls f(k) for every particle in the cells around p (each cell once).
  template <class F>
  void around(const Vec3d& p, F&& f) const {
    const std::array<int, 3> c = cell_of(p);
    std::array<std::array<int, 3>, 3> axis{};
    std::array<int, 3> count{};
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      for (int d = -1; d <= 1; ++d) {
        int v = c[k] + d;
        if (a < 2) {
          v = ((v % n_[k]) + n_[k]) % n_[k];
        } else if (v < 0 || v >= n_[k]) {
          continue;
        }
        const auto& seen = axis[k];
        if (std::find(seen.begin(), seen.begin() + count[k], v) != seen.begin() + count[k])
          continue;
        axis[k][static_cast<std::size_t>(count[k]++)] = v;
      }
    }
    for (int iz = 0; iz < count[2]; ++iz)
      for (int iy = 0; iy < count[1]; ++iy)
        for (int ix = 0; ix < count[0]; ++ix) {
          const std::size_t cell = index({axis[0][static_cast<std::size_t>(ix)],
                                          axis[1][static_cast<std::size_t>(iy)],
                                          axis[2][static_cast<std::size_t>(iz)]});
          for (std::uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) f(slots_[s]);
        }
  }

 private:
  std::array<int, 3> cell_of(const Vec3d& p) const {
    std::array<int, 3> c{};
    const double u[3] = {p.x() - box_.lx * std::floor(p.x() / box_.lx),
                         p.y() - box_.ly * std::floor(p.y() / box_.ly), p.z() - z0_};
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      const double v = u[a] / w_[k];
      // (NaN and out-of-range centres clamp to an edge cell; the stability guard reports them.)
      c[k] = v >= 0.0 ? std::min(n_[k] - 1, static_cast<int>(v)) : 0;
    }
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return static_cast<std::size_t>(c[0]) +
           static_cast<std::size_t>(n_[0]) *
               (static_cast<std::size_t>(c[1]) + static_cast<std::size_t>(n_[1]) * c[2]);
  }

  PackingBox box_;
  double z0_ = 0.0;
  std::array<int, 3> n_{};
  std::array<double, 3> w_{};
  std::vector<std::uint32_t> start_, slots_;
};

}  // namespace

GhostRule make_ghost_rule(const Comm& comm, std::span<const Vec3d> x, std::span<const double> reach,
                          double skin, std::size_t max_big) {
  if (x.size() != reach.size())
    throw std::invalid_argument("mgcd::dist: " + std::to_string(reach.size()) + " reaches for " +
                                std::to_string(x.size()) + " centres");
  GhostRule rule;
  rule.skin = skin;
  rule.big_start.assign(static_cast<std::size_t>(comm.size()) + 1, 0);
  const std::uint64_t n = comm.sum(std::uint64_t{x.size()});
  double largest = 0.0;
  for (double r : reach) largest = std::max(largest, r);
  largest = comm.max(largest);
  rule.cut = largest;
  if (n == 0) return rule;
  // (Bounds, not the exact order statistics: the cut only has to be the same on every rank,
  // and a reach of one size with its margins ties in a few buckets that an exact median would
  // gather whole.)
  const std::uint64_t ks[2] = {quantile_rank(0.5, n), n > max_big ? n - 1 - max_big : 0};
  const std::vector<double> at = global_kth_bounds(comm, reach, largest, ks);
  const double cut = std::max(2.0 * at[0], n > max_big ? at[1] : 0.0);
  if (!(cut < largest)) return rule;  // nobody is big: one shell
  rule.cut = cut;
  std::vector<BigRecord> mine;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (reach[k] > cut)
      mine.push_back({{x[k].x(), x[k].y(), x[k].z()}, reach[k], comm.rank()});
  const std::vector<BigRecord> all = comm.allgather_values(std::span<const BigRecord>(mine));
  rule.big.reserve(all.size());
  for (const BigRecord& b : all) {
    rule.big.push_back({Vec3d(b.x[0], b.x[1], b.x[2]), b.reach, b.rank});
    rule.big_reach = std::max(rule.big_reach, b.reach);
    ++rule.big_start[static_cast<std::size_t>(b.rank) + 1];
  }
  for (std::size_t r = 1; r < rule.big_start.size(); ++r)
    rule.big_start[r] += rule.big_start[r - 1];
  return rule;
}

void ghost_targets(const Comm& comm, const BrickGrid& grid, const GhostRule& rule,
                   std::span<const Vec3d> x, std::span<const double> reach, GhostTargets& out) {
  if (x.size() != reach.size())
    throw std::invalid_argument("mgcd::dist: " + std::to_string(reach.size()) + " reaches for " +
                                std::to_string(x.size()) + " centres");
  const int me = comm.rank();
  // (k, rank) for the owned particles near another rank's big sphere: the spheres near this
  // rank's own particles found through a cell list of the owned centres.
  // The owned particles of reach <= cut are found through a cell list of their centres (cells
  // as wide as their farthest reach to a big sphere); the few bigger ones are tested directly.
  std::vector<std::pair<std::uint32_t, int>> near_big;
  if (!rule.big.empty() && !x.empty()) {
    const PackingBox& box = grid.box();
    std::vector<Vec3d> small_x;
    std::vector<std::uint32_t> small_k, big_k;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (reach[k] <= rule.cut) {
        small_x.push_back(x[k]);
        small_k.push_back(static_cast<std::uint32_t>(k));
      } else {
        big_k.push_back(static_cast<std::uint32_t>(k));
      }
    }
    const CellList cells(box, small_x, (rule.cut + rule.big_reach + rule.skin) * kSlack);
    const auto within = [&](std::uint32_t k, const GhostRule::Big& b) {
      const double dx = min_image(x[k].x() - b.x.x(), box.lx);
      const double dy = min_image(x[k].y() - b.x.y(), box.ly), dz = x[k].z() - b.x.z();
      const double w = (reach[k] + b.reach + rule.skin) * kSlack;
      return dx * dx + dy * dy + dz * dz <= w * w;
    };
    for (const GhostRule::Big& b : rule.big) {
      if (b.rank == me) continue;
      cells.around(b.x, [&](std::uint32_t s) {
        if (within(small_k[s], b)) near_big.emplace_back(small_k[s], b.rank);
      });
      for (std::uint32_t k : big_k)
        if (within(k, b)) near_big.emplace_back(k, b.rank);
    }
    std::sort(near_big.begin(), near_big.end());
    near_big.erase(std::unique(near_big.begin(), near_big.end()), near_big.end());
  }
  out.start.assign(1, 0);
  out.ranks.clear();
  out.start.reserve(x.size() + 1);
  std::vector<int> shell;
  std::size_t b = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    grid.ghost_ranks(x[k], (reach[k] + rule.cut + rule.skin) * kSlack, shell);
    const std::size_t first = out.ranks.size();
    out.ranks.insert(out.ranks.end(), shell.begin(), shell.end());
    for (; b < near_big.size() && near_big[b].first == k; ++b) out.ranks.push_back(near_big[b].second);
    if (out.ranks.size() - first > shell.size()) {
      std::sort(out.ranks.begin() + static_cast<std::ptrdiff_t>(first), out.ranks.end());
      out.ranks.erase(std::unique(out.ranks.begin() + static_cast<std::ptrdiff_t>(first),
                                  out.ranks.end()),
                      out.ranks.end());
    }
    out.start.push_back(static_cast<std::uint32_t>(out.ranks.size()));
  }
}

void ghost_targets_brute(const PackingBox& box, double skin, const Vec3d& x, double reach, int own,
                         std::span<const Vec3d> all_x, std::span<const double> all_reach,
                         std::span<const int> all_owner, std::vector<int>& out) {
  out.clear();
  for (std::size_t j = 0; j < all_x.size(); ++j) {
    const int r = all_owner[j];
    if (r == own) continue;
    if (distance(box, x, all_x[j]) <= reach + all_reach[j] + skin) out.push_back(r);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace mgcd::dist
