#pragma once
/// The run's global decisions made from exact reductions over every rank's owned particles, so
/// that every rank, and the one-process run of the same state, decide the same step:
///  - the neighbour list's rebuild test: the two largest d_k (displacement plus growth since
///    the last build) of all particles;
///  - the speed margins' reference speed: the k-th smallest speed of all particles, the value
///    the one-process NeighborList picks (quantile q: k = floor(q (n - 1))).
/// Maxima and order statistics are exact, so the rank count cannot change them.

#include <cstdint>
#include <span>
#include <vector>

#include "mgcd/dem/detail/top_two.hpp"
#include "mgcd/dist/comm.hpp"

namespace mgcd::dist {

/// The two largest values of a multiset, as dem's rebuild test takes them.
using TopTwo = dem::detail::TopTwo;

/// The two largest of every rank's values (each rank passes the top two of its own).
[[nodiscard]] TopTwo global_top_two(const Comm& comm, TopTwo mine);

/// The k-th smallest (0-based) of all ranks' values, k < the total count; values >= 0 and
/// finite (speeds). Buckets of [0, max] counted on every rank and summed, then the values of
/// the one bucket that holds rank k gathered: about 8 KiB plus that bucket per rank.
[[nodiscard]] double global_kth_smallest(const Comm& comm, std::span<const double> mine,
                                         std::uint64_t k);

/// For each k of `ks` (0-based, below the total count), a bound b >= the k-th smallest of all
/// ranks' values, above it by at most about max / 1024: the upper edge of the bucket of
/// [0, max] (1024 buckets) that holds rank k. max is the global maximum (the caller's, already
/// reduced); values >= 0. One sum of 8 KiB per call, however the values tie: for decisions
/// that need a side of a quantile, not its value (the ghost rule's cut). The same on every rank
/// and for any rank count.
[[nodiscard]] std::vector<double> global_kth_bounds(const Comm& comm, std::span<const double> mine,
                                                    double max, std::span<const std::uint64_t> ks);

/// k of a quantile over n values, as the one-process reference speed takes it.
[[nodiscard]] std::uint64_t quantile_rank(double quantile, std::uint64_t n) noexcept;

}  // namespace mgcd::dist
