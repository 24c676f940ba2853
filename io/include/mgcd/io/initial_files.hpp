#pragma once
/// Initial states from files, for runs that start from a given configuration (e.g. the peers'
/// inputs, so that mgcd and LIGGGHTS/LAMMPS run the same particles).
///
/// CSV: header exactly `x,y,z,r,vx,vy,vz` (or `x,y,z,r`: velocities zero), one particle per row
///   in SI units (m, m/s); ids are the row numbers 0..n-1, species 0. The file has no box.
/// LAMMPS data file (atom_style sphere, as tests/dem/peers/make_states.py, LAMMPS and LIGGGHTS
///   write): header counts and `xlo xhi`, `ylo yhi`, `zlo zhi`; an `Atoms` section of
///   `id type diameter density x y z [ix iy iz]`, an optional `Velocities` section of
///   `id vx vy vz wx wy wz`. The box becomes lx = xhi - xlo, ly = yhi - ylo, height = zhi;
///   x, y are shifted by -xlo, -ylo (the bottom wall stays at z = 0, as the peers'
///   `wall/gran zplane 0.0`). species = type - 1, id = the atom id.
/// Every malformed input is an Error naming the file and the line.

#include <filesystem>
#include <string_view>
#include <vector>

#include "mgcd/dem/initial_state.hpp"

namespace mgcd::io {

/// Positions, radii and velocities (box left at its default: the caller sets it).
[[nodiscard]] dem::InitialState parse_initial_csv(std::string_view text, std::string_view source);
[[nodiscard]] dem::InitialState read_initial_csv(const std::filesystem::path& path);

struct LammpsData {
  dem::InitialState state;       ///< Box, positions, radii, velocities, omegas, species, ids.
  std::vector<double> density;   ///< Per atom (kg/m^3), in the order of state.
  std::size_t atom_types = 0;    ///< As declared by the header.
};
[[nodiscard]] LammpsData parse_lammps_data(std::string_view text, std::string_view source);
[[nodiscard]] LammpsData read_lammps_data(const std::filesystem::path& path);

}  // namespace mgcd::io
