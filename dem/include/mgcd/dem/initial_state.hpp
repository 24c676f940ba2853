#pragma once
/// Where a run starts: the packing box and the particles' initial arrays. dem reads no files:
/// io turns a CSV (x, y, z, r, vx, vy, vz) or a LAMMPS data file (the peers' gen_init.py) into an
/// InitialState; make_growing_state builds the paper's growing protocol.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mgcd/dem/particle_store.hpp"

namespace mgcd::dem {

/// The paper's box: periodic in x on [0, lx) and in y on [0, ly), a bottom wall at z = 0, no top.
/// `height` bounds the initial placement and is the detector's nominal z extent; particles may
/// rise above it (the top is open).
struct PackingBox {
  double lx = 1.0;      ///< (m)
  double ly = 1.0;      ///< (m)
  double height = 2.0;  ///< (m)
};

struct InitialState {
  PackingBox box;
  std::vector<Vec3d> position;          ///< Centres (m); x, y may lie outside [0, l) (wrapped).
  std::vector<double> radius;           ///< TARGET radii (m), > 0.
  std::vector<Vec3d> velocity;          ///< (m/s); empty: all zero.
  std::vector<Vec3d> omega;             ///< (rad/s); empty: all zero.
  std::vector<std::uint32_t> species;   ///< Empty: all 0.
  std::vector<std::uint64_t> id;        ///< Empty: 0 .. n-1.
};

/// "" when the state can be run with this skin, else the first problem, naming the particle:
/// array sizes, non-finite values, radius <= 0, a box side not above 4 (R_max + skin/2) (a
/// particle's skin box must be shorter than half a period for minimum-image pairs).
[[nodiscard]] std::string validate(const InitialState& s, double skin);

/// The paper's box for these radii (Sec. IV.B): volume = volume_factor x the particles' total
/// volume, height = aspect x the (square) horizontal side.
[[nodiscard]] PackingBox paper_box(std::span<const double> radii, double volume_factor = 2.0,
                                   double aspect = 2.0);

/// The growing protocol's start (Sec. IV.B): centres uniform in the paper's box (x, y in
/// [0, L), z in [R_i, H - R_i]), zero velocities, the given target radii and species. Same seed,
/// same state on every platform (mgcd::workloads::Rng).
[[nodiscard]] InitialState make_growing_state(std::vector<double> radii, std::uint64_t seed,
                                              std::vector<std::uint32_t> species = {});

/// Radii of the paper's cases: n_big of r_big then n_small of r_small.
[[nodiscard]] std::vector<double> binary_radii(std::size_t n_big, double r_big,
                                               std::size_t n_small, double r_small);
/// Species labels matching binary_radii: 0 for big, 1 for small.
[[nodiscard]] std::vector<std::uint32_t> binary_species(std::size_t n_big, std::size_t n_small);

}  // namespace mgcd::dem
