#pragma once
/// The Eq. 17 packing density of the bed, robust to spheres in flight.
///
/// The paper puts the measuring plane a set distance under "the highest particle top". In a
/// growing-protocol run a few spheres (mostly small ones squeezed out while the radii grow) can
/// be thrown metres up and still be in flight when the run ends; one such sphere moves the plane
/// into the air and the density to nonsense. The bed's top is therefore the highest top of the
/// spheres that touch another sphere or the floor; spheres with no contact above it are counted
/// as airborne and reported. In a bed at rest both tops are the same sphere's; the measure then
/// equals the literal Eq. 17 (dem::packing_density). Before any sphere touches, it falls back
/// to the highest top of all.

#include <cstddef>
#include <cstdint>
#include <span>

#include "mgcd/dem/measures.hpp"
#include "mgcd/dem/simulation.hpp"

namespace mgcd::dem {

struct BedDensity {
  PackingDensity bed;        ///< Eq. 17 under the bed's top (top = bed top).
  double highest_top = 0.0;  ///< max(z + R) over all spheres, airborne ones included (m).
  std::size_t airborne = 0;  ///< Spheres without contact whose top is above the bed's top.
};

[[nodiscard]] BedDensity bed_density(const Simulation& sim, double below_top);
/// The same from the particles' positions and radii and their contacts (pairs, plus 1 when
/// touching the wall: Simulation::coordination), e.g. a distributed run's particles gathered
/// in one-process slot order (then the same bits as one process).
[[nodiscard]] BedDensity bed_density(const ParticleStore& p, const PackingBox& box,
                                     std::span<const std::uint32_t> coordination,
                                     double below_top);

}  // namespace mgcd::dem
