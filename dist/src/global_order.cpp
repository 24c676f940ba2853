#include "mgcd/dist/global_order.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "mgcd/dem/morton_split.hpp"

namespace mgcd::dist {

dem::MortonFrame global_frame(const Comm& comm, const dem::ParticleStore& p,
                              const dem::PackingBox& box, std::span<const Pair> pairs,
                              std::span<const std::uint64_t> global_slot,
                              std::span<const std::uint8_t> owned) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (owned[k] == 0) continue;
    lo = std::min(lo, p.position[k].z());
    hi = std::max(hi, p.position[k].z());
  }
  dem::MortonFrame f;
  f.z_lo = comm.min(lo);
  f.z_extent = dem::morton_z_extent(f.z_lo, comm.max(hi));
  std::vector<std::uint64_t> weight(dem::kZCells, 0);
  dem::add_split_weights(p, box, pairs, f, global_slot, owned.data(), weight);
  comm.sum(std::span<std::uint64_t>(weight));
  f.split = dem::balanced_split(weight);
  return f;
}

void global_renumber(const Comm& comm, const dem::PackingBox& box, const dem::MortonFrame& frame,
                     std::span<const dem::Vec3d> position, std::span<const std::uint64_t> old_slot,
                     std::vector<std::uint64_t>& new_slot) {
  const std::size_t n = position.size();
  new_slot.assign(old_slot.begin(), old_slot.end());
  if (comm.sum(std::uint64_t{n}) < 2) return;
  std::vector<std::uint64_t> mine(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (old_slot[k] > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("global_renumber: a global slot beyond 2^32 - 1");
    mine[k] = (dem::split_morton_key(position[k], box, frame) << 32) | old_slot[k];
  }
  std::vector<std::uint64_t> all = comm.allgather_values(std::span<const std::uint64_t>(mine));
  std::sort(all.begin(), all.end());
  for (std::size_t k = 0; k < n; ++k)
    new_slot[k] =
        static_cast<std::uint64_t>(std::lower_bound(all.begin(), all.end(), mine[k]) - all.begin());
}

}  // namespace mgcd::dist
