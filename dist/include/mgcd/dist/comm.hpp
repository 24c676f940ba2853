#pragma once
/// The process group of a distributed run (one MPI communicator) and the few collective
/// operations the decomposition needs. This header does not include mpi.h: only
/// dist/src/comm.cpp does, so nothing else in the project sees MPI.
///
/// Every collective must be called by every rank of the group in the same order (MPI's rule);
/// the results are the same on every rank and do not depend on the rank count where the
/// functions say so (exact maxima, integer sums, gathers in rank order).
///
/// Errors: MPI's own errors abort the job (MPI_ERRORS_ARE_FATAL, the default), so a failed
/// collective never hangs the other ranks; a buffer MPI cannot count (2^31 bytes or more to one
/// rank) throws std::length_error naming the size before anything is sent.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace mgcd::dist {

/// Whether this process was started by an MPI launcher (mpirun / mpiexec of OpenMPI, MPICH's
/// Hydra, srun with PMI or PMIx): reads the launchers' environment variables, calls no MPI. A
/// program that runs alone as well asks this before it starts MPI, so that without mpirun it
/// never touches MPI.
[[nodiscard]] bool launched_by_mpi() noexcept;

/// Initializes MPI for the lifetime of the object (threads: only the creating thread calls
/// MPI; oneTBB's threads inside each rank never do). Without mpirun the program is one rank
/// (MPI's singleton start). Create one, first thing in main (or before the first Comm).
class Runtime {
 public:
  Runtime(int& argc, char**& argv);
  /// Without the command line (MPI does not need it).
  Runtime();
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;
};

/// Bytes, as sent between ranks.
using Bytes = std::vector<std::byte>;

class Comm {
 public:
  /// Every rank of the job (MPI_COMM_WORLD). Needs a live Runtime.
  [[nodiscard]] static Comm world();

  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return size_; }

  [[nodiscard]] double max(double v) const;
  [[nodiscard]] int max(int v) const;
  [[nodiscard]] double min(double v) const;
  [[nodiscard]] std::uint64_t sum(std::uint64_t v) const;
  /// Element-wise sums, in place (the same length on every rank).
  void sum(std::span<std::uint64_t> values) const;
  void barrier() const;

  /// Every rank's bytes, concatenated in rank order; counts[r]: rank r's share.
  [[nodiscard]] Bytes allgather(std::span<const std::byte> mine,
                                std::vector<std::size_t>* counts = nullptr) const;
  /// Every rank's bytes, concatenated in rank order, on rank `root` only (empty elsewhere);
  /// counts[r] (on root): rank r's share.
  [[nodiscard]] Bytes gather(std::span<const std::byte> mine, int root = 0,
                             std::vector<std::size_t>* counts = nullptr) const;
  /// Rank `root`'s bytes on every rank (`bytes` is replaced elsewhere).
  void broadcast(Bytes& bytes, int root = 0) const;
  /// The "did any rank fail?" agreement: every rank's message, and on every rank the first
  /// non-empty one in rank order with its rank (rank -1 and "" when every message is empty).
  struct Agreement {
    int rank = -1;
    std::string message;
    [[nodiscard]] bool failed() const noexcept { return rank >= 0; }
  };
  [[nodiscard]] Agreement agree(const std::string& mine) const;
  /// As allgather when every rank sends the same number of bytes (one collective, not two).
  [[nodiscard]] Bytes allgather_same(std::span<const std::byte> mine) const;
  /// As allgather, for trivially copyable values.
  template <class T>
  [[nodiscard]] std::vector<T> allgather_values(std::span<const T> mine) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const Bytes all = allgather(std::as_bytes(mine));
    std::vector<T> out(all.size() / sizeof(T));
    if (!out.empty()) std::memcpy(out.data(), all.data(), out.size() * sizeof(T));
    return out;
  }
  /// As exchange when this rank knows how many bytes each rank sends it (from[r]): one
  /// collective, not two (the ghost updates between builds). `send` holds the messages in rank
  /// order, sent[r] bytes for rank r; what arrives goes into `into` (resized, in rank order), so
  /// buffers the caller keeps serve step after step without a new allocation.
  void exchange_known(std::span<const std::byte> send, const std::vector<std::size_t>& sent,
                      const std::vector<std::size_t>& from, Bytes& into) const;
  /// Sends to[r] to rank r (to.size() == size()); returns what every rank sent to this one,
  /// concatenated in rank order; counts[r]: the bytes from rank r.
  [[nodiscard]] Bytes exchange(const std::vector<Bytes>& to,
                               std::vector<std::size_t>* counts = nullptr) const;

  /// Wall seconds this process has spent inside the collectives above (waiting for the other
  /// ranks included): with a stage's seconds it tells work from waiting.
  [[nodiscard]] static double seconds_in_collectives() noexcept;

  /// Ends every rank of the job with `code` (an error one rank found: the others must not wait
  /// for it in a collective).
  [[noreturn]] void abort(int code) const;

 private:
  Comm(int rank, int size) : rank_(rank), size_(size) {}
  [[nodiscard]] Bytes alltoallv(const std::vector<Bytes>& to, const std::vector<int>& sc,
                                const std::vector<int>& rc) const;
  /// The all-to-all of `send` (sc[r] bytes for rank r, in rank order) into `into` (resized).
  void alltoallv_into(std::span<const std::byte> send, const std::vector<int>& sc,
                      const std::vector<int>& rc, Bytes& into) const;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace mgcd::dist
