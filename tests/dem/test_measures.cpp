// Packing density (Eq. 17), sphere-slab volumes, profiles, contact statistics.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fixtures.hpp"
#include "mgcd/dem/measures.hpp"

namespace mgcd::dem {
namespace {

ParticleStore store_of(const std::vector<Vec3d>& x, double r) {
  ParticleStore p;
  p.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    p.position[i] = x[i];
    p.radius[i] = p.target_radius[i] = r;
  }
  p.set_mass_properties(7800.0);
  return p;
}

TEST(SlabVolume, CapsAndWholeSphere) {
  const double r = 0.3, pi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(sphere_slab_volume(0.0, r, -1.0, 1.0), 4.0 / 3.0 * pi * r * r * r);
  EXPECT_NEAR(sphere_slab_volume(0.0, r, 0.0, 1.0), 2.0 / 3.0 * pi * r * r * r, 1e-15);
  const double h = 0.1;  // cap of height h: pi h^2 (3r - h) / 3
  EXPECT_NEAR(sphere_slab_volume(0.0, r, r - h, 5.0), pi * h * h * (3 * r - h) / 3.0, 1e-15);
  EXPECT_EQ(sphere_slab_volume(0.0, r, 0.5, 0.6), 0.0);
  // Slabs add up.
  EXPECT_NEAR(sphere_slab_volume(0.1, r, -0.1, 0.05) + sphere_slab_volume(0.1, r, 0.05, 0.3),
              sphere_slab_volume(0.1, r, -0.1, 0.3), 1e-16);
}

// Perfect FCC of touching spheres, measured through whole-cell slabs: pi / (3 sqrt 2).
TEST(PackingDensity, FccBlock) {
  const double a = 0.2, r = a / (2.0 * std::sqrt(2.0));
  const int nx = 5, ny = 4, nz = 8;
  const Vec3d basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Vec3d> x;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (const Vec3d& b : basis) x.push_back(a * (Vec3d(i, j, k) + b));
  const ParticleStore p = store_of(x, r);
  const PackingBox box{nx * a, ny * a, nz * a};
  const double fcc = std::numbers::pi / (3.0 * std::sqrt(2.0));
  EXPECT_NEAR(slab_density(p, box, 2 * a, 6 * a), fcc, 1e-3);
  EXPECT_NEAR(slab_density(p, box, 0.5 * a, 3.5 * a), fcc, 1e-3);  // whole cells, shifted
  EXPECT_NEAR(slab_density(p, box, 0.0, 3 * a), fcc, 1e-12);
  // Eq. 17 API: plane = top - below_top; top = (nz - 1/2) a + r.
  const double top = (nz - 0.5) * a + r;
  const PackingDensity d = packing_density(p, box, top - 5 * a);
  EXPECT_NEAR(d.top, top, 1e-12);
  EXPECT_NEAR(d.plane, 5 * a, 1e-12);
  EXPECT_NEAR(d.density, fcc, 1e-3);
  // A slab that is not whole cells is not the bulk value: the measure resolves layers.
  EXPECT_GT(std::fabs(slab_density(p, box, 2 * a, 2.1 * a) - fcc), 1e-3);
  // The profile averages to the bulk over whole cells.
  const std::vector<double> prof = density_profile(p, box, a / 8, 8 * nz);
  double mean = 0.0;
  for (int b = 16; b < 48; ++b) mean += prof[static_cast<std::size_t>(b)];
  EXPECT_NEAR(mean / 32.0, fcc, 1e-12);
}

TEST(ContactStats, CountsOverlapsAndCoordination) {
  // Three spheres in a row along x with 1 mm overlaps, each pressing 2 mm into the wall.
  const double r = 0.05, z = r - 0.002;
  const ParticleStore p =
      store_of({{0.5, 0.5, z}, {0.5 + 2 * r - 0.001, 0.5, z}, {0.5 + 4 * r - 0.002, 0.5, z}}, r);
  const PackingBox box{1.0, 1.0, 1.0};
  const std::vector<Pair> pairs = {{0, 1, {0, 0, 0}, 0}, {0, 2, {0, 0, 0}, 0}, {1, 2, {0, 0, 0}, 0}};
  const ContactStats s = contact_stats(p, box, pairs);
  EXPECT_EQ(s.pair_contacts, 2u);
  EXPECT_EQ(s.wall_contacts, 3u);
  EXPECT_NEAR(s.max_overlap, 0.002, 1e-12);
  EXPECT_NEAR(s.mean_overlap, (0.001 + 0.001 + 3 * 0.002) / 5.0, 1e-12);
  EXPECT_NEAR(s.coordination, 4.0 / 3.0, 1e-12);
  const auto zc = coordination_numbers(p, box, pairs, false);
  EXPECT_EQ(zc, (std::vector<std::uint32_t>{1, 2, 1}));
  const auto zw = coordination_numbers(p, box, pairs, true);
  EXPECT_EQ(zw, (std::vector<std::uint32_t>{2, 3, 2}));
}

TEST(Energies, TranslationalRotationalPotential) {
  ParticleStore p = store_of({{0, 0, 1.0}}, 0.1);
  p.velocity[0] = Vec3d(1, 2, 2);
  p.omega[0] = Vec3d(0, 0, 10);
  const Energies e = energies(p, 9.8);
  EXPECT_NEAR(e.translational, 0.5 * p.mass[0] * 9.0, 1e-12);
  EXPECT_NEAR(e.rotational, 0.5 * 0.4 * p.mass[0] * 0.01 * 100.0, 1e-12);
  EXPECT_NEAR(e.potential, p.mass[0] * 9.8, 1e-12);
}

}  // namespace
}  // namespace mgcd::dem
