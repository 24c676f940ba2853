#pragma once
// One packing run: scenario (and checkpoint) in, the run folder out.
//
// Order of work: everything that can be wrong with the input (scenario, checkpoint, the
// initial state, the output folder) is checked before anything is written, so a bad run writes
// nothing. Then the step loop:
//   step -> (every frame_interval steps) frame -> (every checkpoint_interval) checkpoint ->
//   (every progress_interval s) progress line -> stop flag?
// and at the end the final frame, a checkpoint, summary.json. Over MPI ranks (mpirun) every rank
// runs this same order in step; rank 0 writes the shared files (pack_engine.hpp).
//
// Run folder:
//   series.pvd, frames/, box.vtu, [contacts.pvd, contacts/]   io::VtuSeries
//   levels.json                                               multigrid level sizes, once
//   checkpoint.bin                                            the latest checkpoint
//   summary.json                                              how the run ended, what it measured

#include "pack_options.hpp"

namespace mgcd::apps {

/// Runs (or tunes) as the options say; returns the exit code. Throws AppError / io::Error /
/// std::exception for the failures that exit 2.
[[nodiscard]] int run_pack(const PackOptions& options);

}  // namespace mgcd::apps
