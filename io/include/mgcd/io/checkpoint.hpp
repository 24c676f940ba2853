#pragma once
/// Checkpoints: everything a resumed run needs (dem::SimulationState) in one versioned binary
/// file, so that Simulation(params, load_checkpoint(f).state) continues bitwise as if the run
/// had never stopped, at any thread count.
///
/// Layout (format version 1), every number in the writer's byte order:
///   header   8 bytes magic "MGCDCKPT", u32 format version, u32 byte-order marker 0x01020304,
///            u64 payload bytes
///   payload  u64 scenario hash, u64 step, f64 box lx, ly, height, u64 particle count n,
///            u64 listed pair count p; then every array of the state as (u64 element count,
///            u32 element bytes, the raw elements): position, velocity, omega, force, torque
///            (n x 3 f64), radius, inv_mass, inv_inertia, target_radius, mass, inertia (n f64),
///            id (n u64), species (n u32), pairs (p x {u32 i, u32 j, i8 shift[3], u8 0}),
///            pair histories (p x 3 f64), ref_position (n x 3 f64), ref_radius (n f64),
///            wall_history (n x 3 f64); then u64 builds, u64 detector_pairs
///   trailer  u64 checksum of every byte before it: XXH64 with seed 0 (xxHash's 64-bit hash)
/// A file of another byte order is refused (the marker reads 0x04030201), not converted.
///
/// Thread-safe: no shared state; each call works on its own file.

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "mgcd/dem/simulation.hpp"

namespace mgcd::io {

/// The format version this build writes and the only one it reads.
inline constexpr std::uint32_t kCheckpointVersion = 1;

/// Writes `state` and the scenario's hash to `path` via AtomicFile (temporary file + rename: an
/// interrupted write leaves the previous checkpoint as it was). Throws Error when `path` exists
/// and !overwrite, or the write fails.
void save_checkpoint(const std::filesystem::path& path, const dem::SimulationState& state,
                     std::uint64_t scenario_hash, bool overwrite);

struct Checkpoint {
  dem::SimulationState state;
  std::uint64_t scenario_hash = 0;  ///< As given to save_checkpoint (the app compares it).
};

/// Reads a checkpoint. Throws Error naming the file and the problem: missing or unreadable,
/// truncated (with the sizes), bad magic (not a checkpoint), unsupported version, other byte
/// order, checksum mismatch (corrupt), inconsistent sizes (an array's count or element size
/// disagrees with the header, a pair names a particle out of range), a value no run continues
/// from (a non-finite number, a mass, inertia, box side or target radius that is not > 0).
/// Nothing is allocated for an array before its size is checked against the file's size.
[[nodiscard]] Checkpoint load_checkpoint(const std::filesystem::path& path);
/// The same over a whole file's bytes in memory; `source` names it in messages.
[[nodiscard]] Checkpoint parse_checkpoint(std::string_view bytes, std::string_view source);

/// The checksum of the format (exposed for tests and tools): the same bytes, the same value on
/// every platform of the same byte order.
[[nodiscard]] std::uint64_t checkpoint_checksum(const void* data, std::size_t bytes) noexcept;

}  // namespace mgcd::io
