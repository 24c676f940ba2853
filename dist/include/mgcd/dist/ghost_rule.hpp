#pragma once
/// Which owned particles the other ranks need as ghosts at a neighbour build.
///
/// Rank r needs particle k (owned elsewhere) when some particle j that r owns lies within
/// L_k + L_j + skin of it (L the listed reach R + m; x and y as minimum images): that pair is
/// listed. One shell for all partners, L_k + max L + skin from r's brick, covers it, but with
/// a size ratio of 10 it sends every small sphere as far as a big one's reach (B late on 2
/// ranks: 0.44 ghosts per owned sphere). The rule here splits the partners at a reach `cut`:
/// - those of reach <= cut are covered by the brick shell L_k + cut + skin;
/// - the few of reach > cut ("big") are published to every rank at the build, and k goes to a
///   big sphere's rank when it lies within L_k + L_big + skin of that sphere.
/// The cut is twice the median reach, raised so that at most max_big spheres are big (both
/// taken from one histogram of the reaches: bounds a 1/1024 of the largest reach above the
/// order statistics at most, global_kth_bounds). With
/// one size nobody is big and the rule is the one shell. Every rank computes the same rule.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/dist/brick_grid.hpp"
#include "mgcd/dist/comm.hpp"

namespace mgcd::dist {

struct GhostRule {
  double skin = 0.0;
  double cut = 0.0;        ///< The brick shell's partner reach: the largest reach not big.
  double big_reach = 0.0;  ///< The largest reach of a big sphere (0 when there is none).
  struct Big {
    Vec3d x;
    double reach = 0.0;
    int rank = 0;
  };
  std::vector<Big> big;                 ///< Every rank's big spheres, in rank order.
  std::vector<std::uint32_t> big_start;  ///< Rank r's are big[big_start[r], big_start[r + 1]).
};

/// The rule of a build from every rank's owned centres and reaches (collective).
[[nodiscard]] GhostRule make_ghost_rule(const Comm& comm, std::span<const Vec3d> x,
                                        std::span<const double> reach, double skin,
                                        std::size_t max_big = 4096);

/// Per owned particle k, the ranks that need it: ranks[start[k] .. start[k + 1]), ascending.
struct GhostTargets {
  std::vector<std::uint32_t> start{0};
  std::vector<int> ranks;
};

/// The targets of this rank's owned particles (centres x, reaches `reach`) under `rule`: a
/// superset of ghost_targets_brute's, every rank's brick shell walked once per particle and the
/// big spheres' neighbourhoods through a cell list of the owned centres.
void ghost_targets(const Comm& comm, const BrickGrid& grid, const GhostRule& rule,
                   std::span<const Vec3d> x, std::span<const double> reach, GhostTargets& out);

/// The brute-force twin of the need itself: for a particle at x of reach L (owner `own`), the
/// ranks r != own that own a particle j (all_x, all_reach, all_owner: every rank's) within
/// L + L_j + skin (minimum images on x and y), ascending.
void ghost_targets_brute(const PackingBox& box, double skin, const Vec3d& x, double reach, int own,
                         std::span<const Vec3d> all_x, std::span<const double> all_reach,
                         std::span<const int> all_owner, std::vector<int>& out);

}  // namespace mgcd::dist
