#pragma once
/// Where a window of steps spends its time, measured with the parallel layer's profiler
/// (mgcd::par::profile_start): per stage, the wall seconds, the thread-seconds of work inside
/// parallel calls, the critical path of those calls (the sum of each call's longest piece), and
/// the serial seconds (outside parallel calls, or in calls of one piece: one thread works, the
/// others wait); plus a count of the bytes the step's arrays move. From a window cut into p
/// pieces it projects the time of a step on p threads:
///
///   T(p) = max( S + sum_r max(W_r / p, C_r),  S + B / BW(p) )
///
/// with S the serial seconds, W_r and C_r the work and critical path of stage r, B the bytes per
/// step and BW(p) = min(p * bw_core, bw_socket) (Amdahl with a critical path, Brent's bound,
/// and a bandwidth roof). The speedup is T_1 / T(p), T_1 = S + sum_r W_r measured on one piece.

#include <cstdint>
#include <string>
#include <vector>

#include "mgcd/core/parallel.hpp"

namespace mgcd::dem {

class Simulation;

struct StepProfile {
  int threads = 0;              ///< Threads the window ran on.
  std::size_t pieces = 0;       ///< Pieces of the forces stage.
  std::uint64_t steps = 0;
  std::uint64_t rebuilds = 0;   ///< Neighbour builds in the window.
  std::size_t particles = 0;
  double listed_pairs = 0.0;    ///< Per particle, at the end.
  double touching_pairs = 0.0;  ///< Per particle, at the end.
  double wall = 0.0;            ///< Seconds of the window.
  std::vector<par::ProfileEntry> stages;  ///< The parallel calls, by stage label.
  double outside = 0.0;         ///< Wall seconds outside any parallel call (serial).
  double bytes_per_step = 0.0;  ///< Array traffic of one step (model: step_bytes).

  /// Serial seconds: outside parallel calls plus the calls of one piece.
  [[nodiscard]] double serial() const noexcept;
  /// Thread-seconds of work inside parallel calls of more than one piece, and their critical
  /// path.
  [[nodiscard]] double parallel_work() const noexcept;
  [[nodiscard]] double critical_path() const noexcept;
};

/// Runs `steps` steps of sim under the profiler, cut into `pieces` pieces (0: the automatic
/// cut; the state does not depend on it). Returns the profile.
[[nodiscard]] StepProfile profile_steps(Simulation& sim, std::uint64_t steps, std::uint32_t pieces);

/// Bytes the arrays of one step move through memory (each array of a stage counted once, read
/// and written separately; the pairs' partners counted as one read of the particle's data): a
/// model of the traffic for a bed that does not fit in cache.
[[nodiscard]] double step_bytes(const Simulation& sim);

struct Projection {
  int threads = 0;
  double seconds_per_step = 0.0;
  double speedup = 0.0;      ///< Against one piece.
  bool bandwidth_bound = false;
};
struct MachineModel {
  double bw_core = 10e9;     ///< Bytes/s one core streams (a DDR4/DDR5 server core, ~10 GB/s).
  double bw_socket = 200e9;  ///< Bytes/s of the socket (8-12 DDR5 channels: 200-400 GB/s).
};
/// T(p) (see the top of the file) from a one-piece window and a window cut into p pieces.
[[nodiscard]] Projection project(const StepProfile& one, const StepProfile& cut, int p,
                                 const MachineModel& m = {});

/// A readable report: the stage table of `measured`, its serial fraction, and the projections.
[[nodiscard]] std::string format_profile(const StepProfile& one, const StepProfile& measured,
                                         const std::vector<Projection>& projections,
                                         const MachineModel& m = {});

}  // namespace mgcd::dem
