#pragma once
/// The team behind par::for_pieces (internal to parallel.hpp): a fixed set of helper threads, one
/// per thread index, that run the pieces of owner-computes stages. Thread t (0: the caller) is
/// the home of the pieces k = t, t + T, t + 2T, ... of a call on T threads and runs them first,
/// in order, every call, so a piece's data stays in one core's cache from stage to stage and
/// step to step -- what a task scheduler does not promise (oneTBB's static partitioner let the
/// caller run both pieces of a two-piece call in about one call of eight when its worker was
/// late). A thread done with its own pieces then takes those of other threads that have not
/// started yet: on a shared or oversubscribed machine a thread can be without a core for longer
/// than a piece, and the call would wait for it. Between calls the helpers spin for a short while
/// (a step has several calls a few microseconds apart), then sleep on the call counter.
///
/// Thread-safe for one caller at a time (the caller of for_pieces); a call made from inside a
/// piece runs its pieces on the calling thread.

#include <cstddef>

namespace mgcd::par::detail {

using PieceFn = void (*)(void* context, std::size_t piece);

/// Runs fn(context, k) once for every k in [0, count) on `threads` threads (the caller and
/// threads - 1 helpers), piece k on thread k mod threads unless that thread had not reached it
/// when another ran out of its own. Rethrows the first exception a piece threw, after every
/// piece has run.
void team_run(std::size_t count, std::size_t threads, PieceFn fn, void* context);

}  // namespace mgcd::par::detail
