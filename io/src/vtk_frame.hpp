#pragma once
// Inside mgcd::io: the snapshot of one frame and the .vtu files made from it. VTK itself is
// included by vtk_frame.cpp only; no header of mgcd names a VTK type.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/simulation.hpp"

namespace mgcd::io::detail {

/// What one frame needs, copied from the simulation in the caller's thread, so that the
/// background writer never reads the live state.
struct FrameData {
  std::uint64_t step = 0;
  double time = 0.0;
  dem::PackingBox box;
  std::vector<dem::Vec3d> position, velocity, omega, force;
  std::vector<double> radius;
  std::vector<std::int64_t> id;
  std::vector<std::uint32_t> type, coordination;
  std::vector<std::uint8_t> grid_level;
  bool with_contacts = false;
  /// A contact's j below position.size() is a particle of the frame; j = position.size() + e
  /// (a rank's piece) is partner e, a particle another rank owns, at partner_position[e].
  std::vector<dem::ContactRecord> contacts;
  std::vector<dem::Vec3d> partner_position;
  std::vector<std::int64_t> partner_id;
  // One VTK_VERTEX cell per point: offsets 0..n and connectivity 0..n-1, filled once per
  // particle count and lent to VTK for every frame.
  std::vector<std::int64_t> vertex_offsets, vertex_connectivity;
};

/// Fills `f` from `sim` (VtuSeries gives every frame a fresh FrameData and frees it once the
/// frame is written; a reused one keeps its vectors' capacity).
/// With `owned` (one flag per slot, a rank's piece): only the particles with owned[k] != 0,
/// and the contacts whose i-end is one of them.
void snapshot(const dem::Simulation& sim, bool with_contacts, FrameData& f,
              std::span<const std::uint8_t> owned = {});

/// The particles of `f` as a .vtu at `file` (temporary file + rename). Throws Error.
void write_particles_vtu(const std::filesystem::path& file, const FrameData& f);
/// The contact network of `f` as a .vtu at `file` (temporary file + rename). Throws Error.
void write_contacts_vtu(const std::filesystem::path& file, const FrameData& f);
/// The .pvtu of a frame written as pieces (sources: the pieces' files relative to `file`'s
/// folder), declaring the arrays write_particles_vtu / write_contacts_vtu write (temporary file
/// + rename). Throws Error.
void write_particles_pvtu(const std::filesystem::path& file, const std::vector<std::string>& sources);
void write_contacts_pvtu(const std::filesystem::path& file, const std::vector<std::string>& sources);
/// The packing box as one hexahedron at `file` (temporary file + rename). Throws Error.
void write_box_vtu(const std::filesystem::path& file, const dem::PackingBox& box);

}  // namespace mgcd::io::detail
