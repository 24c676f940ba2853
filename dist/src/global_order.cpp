#include "mgcd/dist/global_order.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "mgcd/dem/morton.hpp"

namespace mgcd::dist {

void global_renumber(const Comm& comm, const dem::PackingBox& box,
                     std::span<const dem::Vec3d> position, std::span<const std::uint64_t> old_slot,
                     std::vector<std::uint64_t>& new_slot) {
  const std::size_t n = position.size();
  new_slot.assign(old_slot.begin(), old_slot.end());
  if (comm.sum(std::uint64_t{n}) < 2) return;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const dem::Vec3d& x : position) {
    lo = std::min(lo, x.z());
    hi = std::max(hi, x.z());
  }
  lo = comm.min(lo);
  hi = comm.max(hi);
  const double extent = dem::morton_z_extent(lo, hi);
  std::vector<std::uint64_t> mine(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (old_slot[k] > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("global_renumber: a global slot beyond 2^32 - 1");
    mine[k] = (dem::morton_key(position[k], box, lo, extent) << 32) | old_slot[k];
  }
  std::vector<std::uint64_t> all = comm.allgather_values(std::span<const std::uint64_t>(mine));
  std::sort(all.begin(), all.end());
  for (std::size_t k = 0; k < n; ++k)
    new_slot[k] =
        static_cast<std::uint64_t>(std::lower_bound(all.begin(), all.end(), mine[k]) - all.begin());
}

}  // namespace mgcd::dist
