#include "mgcd/dem/bed_density.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace mgcd::dem {

BedDensity bed_density(const Simulation& sim, double below_top) {
  return bed_density(sim.particles(), sim.box(), sim.coordination(), below_top);
}

BedDensity bed_density(const ParticleStore& p, const PackingBox& box,
                       std::span<const std::uint32_t> contacts, double below_top) {
  double highest = -std::numeric_limits<double>::infinity();
  double bed_top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double top = p.position[i].z() + p.radius[i];
    highest = std::max(highest, top);
    if (contacts[i] > 0) bed_top = std::max(bed_top, top);
  }
  BedDensity out;
  out.highest_top = p.size() > 0 ? highest : 0.0;
  if (bed_top == -std::numeric_limits<double>::infinity()) bed_top = out.highest_top;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (contacts[i] == 0 && p.position[i].z() + p.radius[i] > bed_top) ++out.airborne;
  out.bed.top = bed_top;
  out.bed.plane = bed_top - below_top;
  out.bed.density = out.bed.plane > 0.0 ? slab_density(p, box, 0.0, out.bed.plane) : 0.0;
  return out;
}

}  // namespace mgcd::dem
